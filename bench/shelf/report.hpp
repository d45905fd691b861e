// Markdown helpers for the benchmark's tables.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace shelf {

std::string fmt(const char* f, double v);  // "—" for NaN

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  std::string str() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace shelf
