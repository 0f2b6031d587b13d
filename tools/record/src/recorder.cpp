#include "comuros/record/recorder.h"

#include <algorithm>

#include "comuros/clock.h"

namespace comuros::record {

Expected<std::vector<const TopicEntry*>> select_topics(const std::vector<std::string>& names, bool all) {
  std::vector<const TopicEntry*> selected;
  if (all) {
    for (const TopicEntry& topic : all_topics()) selected.push_back(&topic);
    return selected;
  }
  for (const std::string& name : names) {
    const TopicEntry* topic = find_topic(name);
    if (topic == nullptr) {
      return make_error(ErrorCode::kInvalidArgument, "'" + name + "' is not a topic of this system (topics: " + topic_names() + ")");
    }
    if (std::find(selected.begin(), selected.end(), topic) == selected.end()) selected.push_back(topic);
  }
  if (selected.empty()) return make_error(ErrorCode::kInvalidArgument, "no topic chosen: give --topics a,b or --all");
  return selected;
}

Expected<std::unique_ptr<Recorder>> Recorder::start(dds::Participant& participant, const std::vector<const TopicEntry*>& topics,
                                                    const std::filesystem::path& file) {
  Header header;
  header.set_version(1);
  header.set_start_unix_s(wall_now_s());
  header.set_domain(participant.options().domain_id);
  header.set_partition(participant.options().partition);
  for (const TopicEntry* topic : topics) {
    TopicInfo* info = header.add_topics();
    info->set_name(topic->name);
    info->set_type(topic->type);
  }
  auto writer = RecordingWriter::create(file, header);
  if (!writer) return writer.error();
  std::unique_ptr<Recorder> recorder(new Recorder());
  recorder->writer_ = std::move(*writer);
  recorder->start_ = std::chrono::steady_clock::now();
  for (const TopicEntry* topic : topics) {
    recorder->subscriptions_.push_back(topic->subscribe(participant, [raw = recorder.get()](const std::string& name, std::string cdr) {
      raw->on_sample(name, std::move(cdr));
    }));
  }
  return recorder;
}

Recorder::~Recorder() { subscriptions_.clear(); }

void Recorder::on_sample(const std::string& topic, std::string cdr) {
  const auto offset = std::chrono::steady_clock::now() - start_;
  Status written = writer_->append(topic, std::chrono::duration_cast<std::chrono::nanoseconds>(offset), cdr);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!written) {
    if (error_.empty()) error_ = written.error().message;
    return;
  }
  ++counts_[topic];
}

std::map<std::string, size_t> Recorder::counts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counts_;
}

std::string Recorder::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

}  // namespace comuros::record
