#pragma once
// HDF5 storage: RAII over the HDF5 C API (Debian's serial 1.10, built thread-safe).
//
// What this layer guarantees:
//   * Every hid_t is owned by a move-only Handle that closes it with the matching H5?close
//     (H5Fclose, H5Gclose, H5Dclose, H5Aclose, H5Sclose, H5Tclose, H5Pclose, H5Oclose,
//     H5Eclose_stack).
//     When every File, Group and Dataset is gone, no HDF5 id is left open.
//   * Every HDF5 call's return value is checked. A failure throws StoreError whose message
//     names the HDF5 function, the file and the object path, followed by HDF5's error stack
//     (function, description, major and minor message of each entry, outermost first).
//   * HDF5's automatic error printing is switched off (H5Eset_auto2) in every thread that
//     uses this layer, so HDF5 never writes to stderr; errors travel in the exception only.
//
// Conventions of the files biped writes (readable by h5py and MATLAB as they are):
//   * numbers are stored little-endian: double as IEEE f64, int32, int64, uint8;
//     arrays have 1 to 3 dimensions, row-major (C order; MATLAB shows them transposed);
//   * strings are UTF-8, variable-length by default (h5py reads them as str); fixed-length
//     strings are NUL-padded (h5py reads them as bytes). Embedded NUL characters are refused;
//   * attribute "units" (scalar string) on every dataset: SI, "1" for dimensionless; either
//     one unit for every element, or a comma-separated list with one unit per column
//     ("m, m, rad, ...");
//   * attribute "columns" (1-D string array, one name per index of axis 1) on 2-D and 3-D
//     datasets; 3-D datasets also carry "components" (names along axis 2); every dataset
//     of rank >= 2 carries "dims" (one name per axis). Dataset::columns() also accepts a
//     single comma-separated string, as files written by other tools may hold;
//   * integer datasets holding an enum carry "value_names": value_names[v] names value v.
//
// Threads: the library serializes calls internally, but one File (and the Groups and
// Datasets opened from it) must be used by one thread at a time.
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace biped::store {

// Any failure of the store layer: an HDF5 call that failed, a wrong shape, type or path.
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
// Switches HDF5's automatic error printing off for the calling thread (once per thread:
// with the thread-safe library each thread has its own error stack and settings).
void quiet_hdf5() noexcept;
}  // namespace detail

// Owns one HDF5 id and closes it with Close. Move-only.
template <herr_t (*Close)(hid_t)>
class Handle {
 public:
  Handle() noexcept = default;
  explicit Handle(hid_t id) noexcept : id_(id) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t get() const noexcept { return id_; }
  bool valid() const noexcept { return id_ >= 0; }
  explicit operator bool() const noexcept { return valid(); }
  // Closes now; returns the close function's status (the destructor ignores it).
  herr_t close() noexcept {
    herr_t r = 0;
    if (id_ >= 0) {
      detail::quiet_hdf5();
      r = Close(id_);
      id_ = H5I_INVALID_HID;
    }
    return r;
  }
  void reset() noexcept { (void)close(); }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

using FileId = Handle<H5Fclose>;
using GroupId = Handle<H5Gclose>;
using DatasetId = Handle<H5Dclose>;
using AttributeId = Handle<H5Aclose>;
using DataspaceId = Handle<H5Sclose>;
using DatatypeId = Handle<H5Tclose>;
using PropertyListId = Handle<H5Pclose>;
using ErrorStackId = Handle<H5Eclose_stack>;

// The numeric element types the store writes and reads.
template <typename T>
inline constexpr bool kIsStorable =
    std::is_same_v<T, double> || std::is_same_v<T, std::int32_t> ||
    std::is_same_v<T, std::int64_t> || std::is_same_v<T, std::uint8_t>;

enum class StringKind { kVariable, kFixed };
enum class ElementType { kDouble, kInt32, kInt64, kUInt8, kString, kOther };
const char* to_string(ElementType t);

// A dense row-major array read from a dataset.
template <typename T>
struct Array {
  std::vector<hsize_t> shape;  // empty for a scalar dataset
  std::vector<T> data;         // product(shape) elements, row-major
  std::size_t size() const { return data.size(); }
};

// Options for write_array.
struct ArrayOptions {
  int deflate_level = 0;  // 0: contiguous, uncompressed; 1..9: chunked, shuffle + deflate
};

// Something attributes attach to: a file (its root group), a group or a dataset.
class Object {
 public:
  virtual ~Object() = default;
  virtual hid_t id() const = 0;
  const std::string& file_path() const { return file_path_; }
  const std::string& path() const { return path_; }  // object path inside the file, "/..."

  // Attributes. write_attr_* replaces an attribute of the same name.
  void write_attr_double(const std::string& name, double value);
  void write_attr_int64(const std::string& name, std::int64_t value);
  void write_attr_string(const std::string& name, const std::string& value,
                         StringKind kind = StringKind::kVariable);
  void write_attr_strings(const std::string& name, const std::vector<std::string>& values,
                          StringKind kind = StringKind::kVariable);  // 1-D string array
  double read_attr_double(const std::string& name) const;      // float or integer attribute
  std::int64_t read_attr_int64(const std::string& name) const;  // integer attribute
  std::string read_attr_string(const std::string& name) const;  // one string (either kind)
  std::vector<std::string> read_attr_strings(const std::string& name) const;  // any shape, flattened
  bool has_attr(const std::string& name) const;
  void delete_attr(const std::string& name);
  std::vector<std::string> attr_names() const;  // in name order

  // Flushes the whole file this object lives in to disk (H5Fflush, global scope).
  void flush();

 protected:
  Object() = default;
  Object(std::string file_path, std::string path)
      : file_path_(std::move(file_path)), path_(std::move(path)) {}
  Object(Object&&) noexcept = default;
  Object& operator=(Object&&) noexcept = default;
  std::string child_path(const std::string& name) const;

  std::string file_path_;
  std::string path_;
};

class Group;

// A dataset: numeric arrays of 1–3 dims (or scalar), string arrays, or an extendable 1-D
// table (created by Location::create_extendable) that grows by append.
class Dataset : public Object {
 public:
  Dataset() = default;
  Dataset(DatasetId id, std::string file_path, std::string path)
      : Object(std::move(file_path), std::move(path)), id_(std::move(id)) {}
  hid_t id() const override { return id_.get(); }
  bool valid() const { return id_.valid(); }

  std::vector<hsize_t> shape() const;  // empty for a scalar dataset
  int rank() const;
  std::size_t size() const;  // number of elements
  ElementType element_type() const;

  // Reads the whole dataset. The stored class must match T's (float for double, integer for
  // the integer types), and for integers every stored value must fit T (an int32 dataset
  // reads as int32 or int64, a uint8 one as any of the three; int64 never as int32).
  template <typename T>
  Array<T> read() const;
  std::vector<std::string> read_strings() const;  // any shape, flattened row-major

  // Appends to an extendable 1-D dataset (same type rules as read, in the other direction).
  template <typename T>
  void append(const T* data, std::size_t n);
  template <typename T>
  void append(const std::vector<T>& data) { append(data.data(), data.size()); }
  void append_strings(const std::vector<std::string>& values);

  // The "units" and "columns" attributes (see the file header for their meaning).
  void set_units(const std::string& units) { write_attr_string("units", units); }
  std::string units() const { return read_attr_string("units"); }
  void set_columns(const std::vector<std::string>& names);  // checks names.size() == shape[1]
  std::vector<std::string> columns() const;  // string array, or a comma-separated string split
  // Sets "units", and for rank >= 2 also "columns" (axis 1), "components" (axis 2) and "dims".
  void describe(const std::string& units, const std::vector<std::string>& dims = {},
                const std::vector<std::string>& columns = {},
                const std::vector<std::string>& components = {});

 private:
  DatasetId id_;
};

// A file or a group: what holds groups and datasets. Names may be paths ("runs/0/q");
// a name starting with '/' is taken from the file's root.
class Location : public Object {
 public:
  // Groups. create_group creates missing intermediate groups; it fails if name exists.
  Group create_group(const std::string& name);
  Group open_group(const std::string& name) const;
  Group require_group(const std::string& name);  // open, or create if missing
  // True if every link along the path exists and the last resolves to an object.
  bool exists(const std::string& name) const;
  std::vector<std::string> children() const;  // names of this group's links, in name order
  void remove(const std::string& name);       // unlinks (HDF5 does not reclaim the space)

  // Numeric arrays with 1–3 dims; data holds product(shape) elements, row-major.
  template <typename T>
  Dataset write_array(const std::string& name, const T* data, const std::vector<hsize_t>& shape,
                      const ArrayOptions& options = {});
  template <typename T>
  Dataset write_array(const std::string& name, const std::vector<T>& data,
                      const std::vector<hsize_t>& shape, const ArrayOptions& options = {});
  template <typename T>
  Dataset write_vector(const std::string& name, const std::vector<T>& data,
                       const ArrayOptions& options = {}) {
    return write_array(name, data, {static_cast<hsize_t>(data.size())}, options);
  }
  // Strings: a 1-D array, or one scalar string.
  Dataset write_strings(const std::string& name, const std::vector<std::string>& values,
                        StringKind kind = StringKind::kVariable);
  Dataset write_string(const std::string& name, const std::string& value,
                       StringKind kind = StringKind::kVariable);
  // An empty, chunked 1-D dataset with unlimited size, grown by Dataset::append.
  template <typename T>
  Dataset create_extendable(const std::string& name, hsize_t chunk_elements = 1024,
                            int deflate_level = 0);
  Dataset create_extendable_strings(const std::string& name, hsize_t chunk_elements = 1024);

  Dataset open_dataset(const std::string& name) const;
  template <typename T>
  Array<T> read_array(const std::string& name) const { return open_dataset(name).read<T>(); }
  std::vector<std::string> read_strings(const std::string& name) const {
    return open_dataset(name).read_strings();
  }

 protected:
  using Object::Object;
};

class Group : public Location {
 public:
  Group() = default;
  Group(GroupId id, std::string file_path, std::string path)
      : Location(std::move(file_path), std::move(path)), id_(std::move(id)) {}
  hid_t id() const override { return id_.get(); }
  bool valid() const { return id_.valid(); }

 private:
  GroupId id_;
};

enum class FileMode {
  kCreateTruncate,   // create, replacing an existing file
  kCreateExclusive,  // create, failing if the file exists
  kReadOnly,         // open an existing file for reading
  kReadWrite,        // open an existing file for reading and writing
};

// An HDF5 file. As a Location it is the root group "/"; its attributes are the root's.
// Closing (close() or the destructor) releases the file id; the file itself stays open until
// the last Group or Dataset opened from it is gone too (HDF5's "weak" close degree).
class File : public Location {
 public:
  File() = default;
  File(const std::string& path, FileMode mode);
  hid_t id() const override { return id_.get(); }
  bool valid() const { return id_.valid(); }
  FileMode mode() const { return mode_; }
  Group root() const { return open_group("/"); }
  // Flushes and closes, throwing on failure (the destructor cannot report one).
  void close();
  // True if path names an existing HDF5 file (false for a missing or non-HDF5 file).
  static bool is_hdf5(const std::string& path);
  // A new file held in memory only (HDF5's core driver, no backing store); `name` is for
  // messages. Its bytes, image(), are written by the caller: a full disk is then a failed
  // write() of ours, not a failed H5Fclose (HDF5 1.10 keeps such a file half-closed and
  // crashes in its exit handler).
  static File in_memory(const std::string& name);
  // The bytes of the file as it stands (flushed first): an HDF5 file image.
  std::string image() const;

 private:
  FileId id_;
  FileMode mode_ = FileMode::kReadOnly;
};

// Ids of all kinds open in all files of this process (H5Fget_obj_count(H5F_OBJ_ALL, ...)).
std::size_t open_id_count();

// Joins names with ", " (the form of a per-column "units" string).
std::string join(const std::vector<std::string>& parts, const std::string& sep = ", ");
// Splits at sep and trims spaces around each part ("" gives no parts).
std::vector<std::string> split_list(const std::string& text, char sep = ',');

#define BIPED_STORE_CHECK_TYPE(T) \
  static_assert(kIsStorable<T>, "store: element type must be double, int32_t, int64_t or uint8_t")

template <typename T>
Dataset Location::write_array(const std::string& name, const std::vector<T>& data,
                              const std::vector<hsize_t>& shape, const ArrayOptions& options) {
  BIPED_STORE_CHECK_TYPE(T);
  hsize_t n = 1;
  for (hsize_t d : shape) n *= d;
  if (n != data.size())
    throw StoreError("store: write_array: shape holds " + std::to_string(n) + " elements but " +
                     std::to_string(data.size()) + " were given for '" + child_path(name) +
                     "' in file '" + file_path_ + "'");
  return write_array(name, data.data(), shape, options);
}

#undef BIPED_STORE_CHECK_TYPE

}  // namespace biped::store
