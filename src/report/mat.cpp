#include "report/mat.h"

#include <fmt/format.h>
#include <matio.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <set>
#include <system_error>

#include <dlfcn.h>
#include <unistd.h>

#include "io/error.h"
#include "io/output.h"

#ifndef HEVSIM_MATIO_LIBRARY
#define HEVSIM_MATIO_LIBRARY "libmatio.so.11"
#endif

namespace hevsim::report {
namespace {

// libmatio, and the HDF5, curl, TLS, Kerberos and LDAP libraries it pulls in, are loaded when
// a .mat file is written, not at every start of hevsim: the functions used here are looked
// up by name (matio.h still gives their types).
struct Matio {
  decltype(&::Mat_CreateVer) CreateVer = nullptr;
  decltype(&::Mat_Close) Close = nullptr;
  decltype(&::Mat_VarCreate) VarCreate = nullptr;
  decltype(&::Mat_VarCreateStruct) VarCreateStruct = nullptr;
  decltype(&::Mat_VarFree) VarFree = nullptr;
  decltype(&::Mat_VarSetCell) VarSetCell = nullptr;
  decltype(&::Mat_VarSetStructFieldByName) VarSetStructFieldByName = nullptr;
  decltype(&::Mat_VarWrite) VarWrite = nullptr;
};

Matio load_matio() {
  const char* env = std::getenv("HEVSIM_MATIO_LIBRARY");
  const std::string name = env && *env ? env : HEVSIM_MATIO_LIBRARY;
  void* h = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);  // never closed: loaded once per process
  if (!h)
    throw io::DataError(fmt::format("mat: cannot load the MAT-file library {} ({}): the .mat export needs libmatio "
                                    "(Debian package libmatio11, installed by scripts/setup.sh; HEVSIM_MATIO_LIBRARY "
                                    "names another)",
                                    name, dlerror()));
  Matio m;
  auto find = [&](auto& fn, const char* symbol) {
    void* p = dlsym(h, symbol);
    if (!p) throw io::DataError(fmt::format("mat: {} has no function {}: expected libmatio 1.5", name, symbol));
    static_assert(sizeof fn == sizeof p);
    std::memcpy(&fn, &p, sizeof p);  // an object pointer to a function pointer, as POSIX allows
  };
  find(m.CreateVer, "Mat_CreateVer");
  find(m.Close, "Mat_Close");
  find(m.VarCreate, "Mat_VarCreate");
  find(m.VarCreateStruct, "Mat_VarCreateStruct");
  find(m.VarFree, "Mat_VarFree");
  find(m.VarSetCell, "Mat_VarSetCell");
  find(m.VarSetStructFieldByName, "Mat_VarSetStructFieldByName");
  find(m.VarWrite, "Mat_VarWrite");
  return m;
}

// Loaded on first use (a failed load is tried again at the next use, and reported again).
const Matio& matio() {
  static const Matio m = load_matio();
  return m;
}

struct VarDeleter {
  void operator()(matvar_t* v) const { matio().VarFree(v); }
};
using VarPtr = std::unique_ptr<matvar_t, VarDeleter>;

matvar_t* checked(matvar_t* v, const std::string& name) {
  if (!v) throw std::runtime_error("mat: cannot create the variable " + name);
  return v;
}

matvar_t* double_matrix(const char* name, std::size_t rows, std::size_t cols, const double* data) {
  std::size_t dims[2] = {rows, cols};
  return checked(matio().VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(data), 0),
                 name ? name : "(field)");
}

bool all_numbers(const nlohmann::json& a) {
  for (const auto& e : a)
    if (!e.is_number() && !e.is_boolean()) return false;
  return true;
}

double number(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>() ? 1.0 : 0.0;
  return v.get<double>();
}

matvar_t* make_var(const char* name, const nlohmann::json& v);

matvar_t* make_struct(const char* name, const std::vector<const nlohmann::json*>& elems) {
  // The union of the elements' keys, in order of first appearance, as field names.
  std::vector<std::string> keys, fields;
  std::set<std::string> seen;
  for (const auto* e : elems)
    for (const auto& [k, x] : e->items())
      if (seen.insert(k).second) keys.push_back(k);
  std::vector<const char*> field_ptrs;
  std::set<std::string> used;
  for (const auto& k : keys) {
    auto f = mat_name(k);
    while (!used.insert(f).second) f = mat_name(f + "_");  // names that differ only in stripped characters
    fields.push_back(f);
  }
  for (const auto& f : fields) field_ptrs.push_back(f.c_str());
  std::size_t dims[2] = {1, elems.size()};
  matvar_t* s = checked(matio().VarCreateStruct(name, 2, dims, field_ptrs.empty() ? nullptr : field_ptrs.data(),
                                            static_cast<unsigned>(field_ptrs.size())),
                        name ? name : "(struct)");
  for (std::size_t i = 0; i < elems.size(); ++i)
    for (std::size_t f = 0; f < keys.size(); ++f) {
      const auto it = elems[i]->find(keys[f]);
      matvar_t* fv = it != elems[i]->end() ? make_var(nullptr, *it) : make_var(nullptr, nlohmann::json());
      matio().VarSetStructFieldByName(s, fields[f].c_str(), i, fv);  // the struct owns fv now
    }
  return s;
}

matvar_t* make_var(const char* name, const nlohmann::json& v) {
  if (v.is_null()) return double_matrix(name, 0, 0, nullptr);
  if (v.is_number() || v.is_boolean()) {
    const double d = number(v);
    return double_matrix(name, 1, 1, &d);
  }
  if (v.is_string()) {
    const auto& s = v.get_ref<const std::string&>();
    std::size_t dims[2] = {1, s.size()};
    return checked(matio().VarCreate(name, MAT_C_CHAR, MAT_T_UINT8, 2, dims, const_cast<char*>(s.data()), 0), "(string)");
  }
  if (v.is_object()) return make_struct(name, {&v});
  // Arrays.
  if (all_numbers(v)) {
    std::vector<double> d;
    for (const auto& e : v) d.push_back(number(e));
    return double_matrix(name, d.size(), d.empty() ? 0 : 1, d.data());
  }
  bool matrix = true, objects = true;
  for (const auto& e : v) {
    matrix = matrix && e.is_array() && all_numbers(e) && e.size() == v.front().size();
    objects = objects && e.is_object();
  }
  if (matrix) {
    const std::size_t rows = v.size(), cols = v.front().size();
    std::vector<double> d(rows * cols);
    for (std::size_t i = 0; i < rows; ++i)
      for (std::size_t j = 0; j < cols; ++j) d[j * rows + i] = number(v[i][j]);  // column-major
    return double_matrix(name, rows, cols, d.data());
  }
  if (objects) {
    std::vector<const nlohmann::json*> elems;
    for (const auto& e : v) elems.push_back(&e);
    return make_struct(name, elems);
  }
  // Mixed arrays: a cell array.
  std::size_t dims[2] = {1, v.size()};
  matvar_t* c = checked(matio().VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0), "(cell)");
  for (std::size_t i = 0; i < v.size(); ++i) matio().VarSetCell(c, static_cast<int>(i), make_var(nullptr, v[i]));
  return c;
}

}  // namespace

void require_matio() { matio(); }

std::string mat_name(const std::string& name) {
  std::string out;
  for (char ch : name) out += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  if (out.empty() || !std::isalpha(static_cast<unsigned char>(out.front()))) out = "x" + out;
  if (out.size() > 63) out.resize(63);
  return out;
}

void MatFile::add_vector(const std::string& name, std::vector<double> values) {
  entries_.push_back({mat_name(name), true, std::move(values), {}});
}

void MatFile::add_series(const sim::TimeSeries& series, const std::string& prefix) {
  for (const auto& name : series.names()) {
    const auto values = series.column(name);
    add_vector(prefix + name, std::vector<double>(values.begin(), values.end()));
  }
}

void MatFile::add_struct(const std::string& name, const nlohmann::json& value) {
  entries_.push_back({mat_name(name), false, {}, value});
}

void MatFile::write(const std::filesystem::path& file) const {
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path());
  const auto dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  io::check_output_file(file);  // not onto a folder, not onto an input of the run
  // matio opens by name: the file is written in a fresh private folder beside the target
  // (mkdtemp, 0700: nothing can be planted in it), then renamed into place. The folder is
  // registered while it exists, so that an interrupt removes it.
  std::string private_dir = (dir / ("." + file.filename().string() + ".tmpXXXXXX")).string();
  if (!::mkdtemp(private_dir.data()))
    throw io::DataError(fmt::format("{}: cannot create a folder in {}: {}", file.string(), dir.string(), std::strerror(errno)));
  io::register_temporary(private_dir);
  struct RemoveFolder {
    const std::string& dir;
    ~RemoveFolder() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
      io::unregister_temporary(dir);
    }
  } remove_folder{private_dir};
  const auto tmp = std::filesystem::path(private_dir) / file.filename();
  mat_t* mat = matio().CreateVer(tmp.c_str(), nullptr, MAT_FT_MAT5);
  if (!mat) throw io::DataError(fmt::format("{}: cannot create the .mat file", tmp.string()));
  try {
    for (const auto& e : entries_) {
      VarPtr v(e.is_vector ? double_matrix(e.name.c_str(), e.vector.size(), e.vector.empty() ? 0 : 1, e.vector.data())
                           : make_var(e.name.c_str(), e.value));
      if (matio().VarWrite(mat, v.get(), MAT_COMPRESSION_ZLIB) != 0)
        throw io::DataError(fmt::format("{}: cannot write the variable {}", tmp.string(), e.name));
    }
  } catch (...) {
    matio().Close(mat);
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  matio().Close(mat);
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw io::DataError(fmt::format("{}: cannot replace the file: {}", file.string(), ec.message()));
}

}  // namespace hevsim::report
