#pragma once
// The recorded time series of a run (an observer's record: the physics never writes it).
//
// Each architecture has its own sample type (hybrid/sample.h, conventional/sample.h): a plain
// struct that starts with the driveline columns every car has (DrivelineSample) and adds its
// own, enums and flags as integers, with a static fields() list naming every column with its
// unit. A TimeSeries takes the samples of one type and keeps them as named columns, so that
// the exports (CSV, MAT-file, NumPy) and the plots read any architecture's record alike.
//
// The columns share one block of memory (column by column, each with room for `capacity_`
// rows), reserved once before a run: one allocation instead of one per column. Runs that
// follow one another in a process (a sweep, the Python module, a benchmark) then reuse the
// freed block, where per-column allocations were returned to the system at every free and
// faulted in page by page at every run.
#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <span>
#include <utility>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hevsim::sim {

// The columns every architecture records: the trace, the pedals, the engine, the wheel.
struct DrivelineSample {
  double time_s = 0, target_speed_kmh = 0, speed_kmh = 0, acceleration_m_s2 = 0, distance_m = 0, grade_percent = 0;
  double pedal = 0, brake = 0;
  double engine_speed_rpm = 0, engine_torque_nm = 0, fuel_rate_g_s = 0, coolant_temp_c = 0, cold_factor = 0;
  double friction_brake_torque_nm = 0, wheel_torque_nm = 0, traction_force_n = 0, transmission_drag_w = 0;
};

// One column of a sample type S: its name (with its unit) and the member it reads.
template <class S>
struct Field {
  const char* name;
  std::variant<double S::*, int S::*> member;
  double value(const S& s) const {
    return member.index() == 0 ? s.*std::get<0>(member) : static_cast<double>(s.*std::get<1>(member));
  }
  bool integer() const { return member.index() == 1; }
  void assign(S& s, double v) const {
    if (member.index() == 0) s.*std::get<0>(member) = v;
    else s.*std::get<1>(member) = static_cast<int>(v);
  }
};

// The columns every record opens with (DrivelineSample's trace and pedals), for S's fields().
template <class S>
std::vector<Field<S>> trace_fields() {
  return {{"time_s", &S::time_s},         {"target_speed_kmh", &S::target_speed_kmh},
          {"speed_kmh", &S::speed_kmh},   {"acceleration_m_s2", &S::acceleration_m_s2},
          {"distance_m", &S::distance_m}, {"grade_percent", &S::grade_percent},
          {"pedal", &S::pedal},           {"brake", &S::brake}};
}

class TimeSeries {
 public:
  TimeSeries() = default;
  TimeSeries(const TimeSeries& other);  // the rows recorded, without the spare room
  TimeSeries& operator=(const TimeSeries& other);
  TimeSeries(TimeSeries&& other) noexcept { swap(other); }
  TimeSeries& operator=(TimeSeries&& other) noexcept {
    TimeSeries gone(std::move(other));
    swap(gone);
    return *this;
  }
  void swap(TimeSeries& other) noexcept {
    std::swap(columns_, other.columns_);
    std::swap(values_, other.values_);
    std::swap(rows_, other.rows_);
    std::swap(capacity_, other.capacity_);
    std::swap(type_, other.type_);
  }

  // The first sample appended fixes the columns (its type's fields()); later samples must be of
  // the same type.
  template <class S>
  void append(const S& s) {
    const auto& fields = S::fields();
    if (columns_.empty()) set_columns(fields);
    check_type(static_cast<const void*>(&fields));
    if (rows_ == capacity_) grow(std::max<std::size_t>(2 * capacity_, 256));
    double* row = values_.get() + rows_;
    for (std::size_t j = 0; j < fields.size(); ++j) row[j * capacity_] = fields[j].value(s);
    ++rows_;
  }
  // Room for this many samples of type S (the columns are fixed to S's).
  template <class S>
  void reserve(std::size_t rows) {
    const auto& fields = S::fields();
    if (columns_.empty()) set_columns(fields);
    check_type(static_cast<const void*>(&fields));
    if (rows > capacity_) grow(rows);
  }
  void clear();  // drops the samples, keeps the columns

  std::size_t size() const { return rows_; }
  bool empty() const { return rows_ == 0; }
  std::vector<std::string> names() const;
  bool has(std::string_view name) const;
  bool integer(std::string_view name) const;
  // A column by name (std::out_of_range naming it if the record has no such column).
  std::span<const double> column(std::string_view name) const;
  std::span<double> column(std::string_view name);
  // The samples back as the architecture's type S (std::logic_error if S is not the type
  // recorded), for code that reads one architecture's columns row by row.
  template <class S>
  std::vector<S> rows() const {
    return rows<S>(0, rows_);
  }
  // Rows [begin, end) only.
  template <class S>
  std::vector<S> rows(std::size_t begin, std::size_t end) const {
    const auto& fields = S::fields();
    check_type(static_cast<const void*>(&fields));
    end = std::min(end, rows_);
    begin = std::min(begin, end);
    std::vector<S> out(end - begin);
    for (std::size_t j = 0; j < fields.size(); ++j)
      for (std::size_t i = begin; i < end; ++i) fields[j].assign(out[i - begin], values_[j * capacity_ + i]);
    return out;
  }

  std::string to_csv() const;
  void write_csv(const std::filesystem::path& file) const;  // atomically

 private:
  struct Column {
    std::string name;
    bool integer = false;
  };
  template <class S>
  void set_columns(const std::vector<Field<S>>& fields) {
    type_ = static_cast<const void*>(&fields);
    for (const auto& f : fields) columns_.push_back({f.name, f.integer()});
  }
  void grow(std::size_t capacity);  // keeps the rows recorded
  std::size_t index_of(std::string_view name) const;
  void check_type(const void* fields) const;

  std::vector<Column> columns_;
  std::unique_ptr<double[]> values_;  // column j, row i at [j * capacity_ + i]
  std::size_t rows_ = 0, capacity_ = 0;
  const void* type_ = nullptr;  // the fields() list of the sample type recorded
};

}  // namespace hevsim::sim
