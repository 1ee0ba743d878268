#include "sim/time_series.h"

#include <stdexcept>

#include <fmt/format.h>

#include "io/csv.h"

namespace hevsim::sim {

void TimeSeries::clear() {
  for (auto& c : columns_) c.values.clear();
  rows_ = 0;
}

void TimeSeries::check_type(const void* fields) const {
  if (fields != type_) throw std::logic_error("a time series records the samples of one architecture only");
}

std::vector<std::string> TimeSeries::names() const {
  std::vector<std::string> n;
  for (const auto& c : columns_) n.push_back(c.name);
  return n;
}

bool TimeSeries::has(std::string_view name) const {
  for (const auto& c : columns_)
    if (c.name == name) return true;
  return false;
}

const TimeSeries::Column& TimeSeries::find(std::string_view name) const {
  for (const auto& c : columns_)
    if (c.name == name) return c;
  throw std::out_of_range(fmt::format("the time series has no column '{}'", name));
}

bool TimeSeries::integer(std::string_view name) const { return find(name).integer; }

std::span<const double> TimeSeries::column(std::string_view name) const { return find(name).values; }

std::span<double> TimeSeries::column(std::string_view name) {
  for (auto& c : columns_)
    if (c.name == name) return c.values;
  throw std::out_of_range(fmt::format("the time series has no column '{}'", name));
}

std::string TimeSeries::to_csv() const {
  std::string out;
  for (std::size_t j = 0; j < columns_.size(); ++j) out += (j ? "," : "") + columns_[j].name;
  out += "\n";
  for (std::size_t i = 0; i < rows_; ++i) {
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      if (j) out += ',';
      out += fmt::format("{:.9g}", columns_[j].values[i]);
    }
    out += '\n';
  }
  return out;
}

void TimeSeries::write_csv(const std::filesystem::path& file) const { io::write_file_atomic(file, to_csv()); }

}  // namespace hevsim::sim
