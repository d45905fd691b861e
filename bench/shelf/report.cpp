#include "report.hpp"

#include <cmath>
#include <cstdio>

namespace shelf {

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "—";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string Table::str() const {
  std::ostringstream o;
  o << "|";
  for (const auto& h : header_) o << " " << h << " |";
  o << "\n|";
  for (size_t i = 0; i < header_.size(); ++i) o << (i ? "---:|" : "---|");
  o << "\n";
  for (const auto& r : rows_) {
    o << "|";
    for (const auto& c : r) o << " " << c << " |";
    o << "\n";
  }
  return o.str();
}

}  // namespace shelf
