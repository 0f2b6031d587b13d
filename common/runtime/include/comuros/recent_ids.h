// The most recent ids, bounded: inserting one more than the capacity forgets
// the oldest. For dropping repeats by id within what can really come again (a
// DDS history re-delivered, a journal replayed in order) without growing for
// the whole life of a process.
#pragma once

#include <cstddef>
#include <deque>
#include <string>
#include <unordered_set>

namespace comuros {

class RecentIds {
 public:
  explicit RecentIds(std::size_t capacity) : capacity_(capacity == 0 ? 1 : capacity) {}

  // False if it is already there (and then nothing changes).
  bool insert(const std::string& id) {
    if (!ids_.insert(id).second) return false;
    order_.push_back(id);
    if (order_.size() > capacity_) {
      ids_.erase(order_.front());
      order_.pop_front();
    }
    return true;
  }
  bool contains(const std::string& id) const { return ids_.count(id) > 0; }
  std::size_t size() const { return order_.size(); }
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  std::unordered_set<std::string> ids_;
  std::deque<std::string> order_;  // oldest first
};

}  // namespace comuros
