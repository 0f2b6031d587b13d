// A plain text table with aligned columns, for the benchmarks' readable output.
#pragma once

#include <string>
#include <vector>

namespace comuros::bench {

class Table {
 public:
  explicit Table(std::vector<std::string> header);
  void add(std::vector<std::string> row);
  std::string render() const;

 private:
  std::vector<std::vector<std::string>> rows_;
};

// printf-style number formatting for table cells.
std::string fixed(double value, int decimals);

}  // namespace comuros::bench
