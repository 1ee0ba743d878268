#include "sim/time_series.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "io/csv.h"

namespace hevsim::sim {

TimeSeries::TimeSeries(const TimeSeries& other) : columns_(other.columns_), type_(other.type_) {
  grow(other.rows_);
  for (std::size_t j = 0; j < columns_.size(); ++j)
    std::copy_n(other.values_.get() + j * other.capacity_, other.rows_, values_.get() + j * capacity_);
  rows_ = other.rows_;
}

TimeSeries& TimeSeries::operator=(const TimeSeries& other) {
  if (this != &other) *this = TimeSeries(other);
  return *this;
}

void TimeSeries::clear() { rows_ = 0; }

void TimeSeries::grow(std::size_t capacity) {
  // Not value-initialised: every cell is written before it is read.
  std::unique_ptr<double[]> v(new double[columns_.size() * capacity]);
  for (std::size_t j = 0; j < columns_.size(); ++j)
    std::copy_n(values_.get() + j * capacity_, rows_, v.get() + j * capacity);
  values_ = std::move(v);
  capacity_ = capacity;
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

std::size_t TimeSeries::index_of(std::string_view name) const {
  for (std::size_t j = 0; j < columns_.size(); ++j)
    if (columns_[j].name == name) return j;
  throw std::out_of_range(fmt::format("the time series has no column '{}'", name));
}

bool TimeSeries::integer(std::string_view name) const { return columns_[index_of(name)].integer; }

std::span<const double> TimeSeries::column(std::string_view name) const {
  return {values_.get() + index_of(name) * capacity_, rows_};
}

std::span<double> TimeSeries::column(std::string_view name) { return {values_.get() + index_of(name) * capacity_, rows_}; }

std::string TimeSeries::to_csv() const {
  std::string out;
  for (std::size_t j = 0; j < columns_.size(); ++j) out += (j ? "," : "") + columns_[j].name;
  out += "\n";
  for (std::size_t i = 0; i < rows_; ++i) {
    for (std::size_t j = 0; j < columns_.size(); ++j) {
      if (j) out += ',';
      out += fmt::format("{:.9g}", values_[j * capacity_ + i]);
    }
    out += '\n';
  }
  return out;
}

void TimeSeries::write_csv(const std::filesystem::path& file) const { io::write_file_atomic(file, to_csv()); }

}  // namespace hevsim::sim
