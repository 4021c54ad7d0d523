#include "store/hdf5.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>

namespace biped::store {

namespace detail {
void quiet_hdf5() noexcept {
  thread_local bool quiet = false;
  if (!quiet) {
    // no automatic printing: errors stay on the thread's stack until Ctx::fail_hdf5 reads it.
    quiet = H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0;
  }
}
}  // namespace detail

const char* to_string(ElementType t) {
  switch (t) {
    case ElementType::kDouble: return "double";
    case ElementType::kInt32: return "int32";
    case ElementType::kInt64: return "int64";
    case ElementType::kUInt8: return "uint8";
    case ElementType::kString: return "string";
    case ElementType::kOther: return "other";
  }
  return "other";
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) out += sep;
    out += parts[i];
  }
  return out;
}

std::vector<std::string> split_list(const std::string& text, char sep) {
  std::vector<std::string> out;
  if (text.empty()) return out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(sep, start);
    std::string part = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const auto b = part.find_first_not_of(" \t");
    const auto e = part.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? std::string() : part.substr(b, e - b + 1));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

namespace {

using detail::quiet_hdf5;
using ObjectId = Handle<H5Oclose>;  // an object opened by H5Oopen, whatever its kind

// ---- errors --------------------------------------------------------------------------

herr_t walk_error(unsigned n, const H5E_error2_t* e, void* data) {
  auto& out = *static_cast<std::string*>(data);
  char major[160] = "", minor[160] = "";
  (void)H5Eget_msg(e->maj_num, nullptr, major, sizeof major);
  (void)H5Eget_msg(e->min_num, nullptr, minor, sizeof minor);
  std::string desc = e->desc ? e->desc : "";
  std::replace(desc.begin(), desc.end(), '\n', ' ');  // some descriptions embed ctime()'s newline
  out += "\n  #" + std::to_string(n) + " " + (e->func_name ? e->func_name : "?") + "(): " + desc + " [" +
         major + " / " + minor + "]";
  return 0;
}

// The calling thread's HDF5 error stack as text, outermost call first (the stack is cleared).
std::string error_stack_text() {
  ErrorStackId stack(H5Eget_current_stack());
  if (!stack) return "";
  std::string out;
  (void)H5Ewalk2(stack.get(), H5E_WALK_DOWNWARD, walk_error, &out);
  return out;
}

// The place of a call (file, object path, attribute name) carried into every check.
struct Ctx {
  std::string file;
  std::string object;
  std::string attr;  // empty unless the call concerns an attribute

  std::string where() const {
    std::string w = "(";
    if (!attr.empty()) w += "attribute '" + attr + "' of ";
    return w + "object '" + object + "' in file '" + file + "')";
  }
  // An HDF5 call failed: its name, the place and HDF5's error stack.
  [[noreturn]] void fail_hdf5(const char* func) const {
    const std::string stack = error_stack_text();
    throw StoreError("store: " + std::string(func) + " failed " + where() +
                     (stack.empty() ? std::string() : "; HDF5 error stack:" + stack));
  }
  // A check of the store layer itself failed.
  [[noreturn]] void fail(const char* func, const std::string& what) const {
    (void)H5Eclear2(H5E_DEFAULT);
    throw StoreError("store: " + std::string(func) + ": " + what + " " + where());
  }
  // Return-value checks: negative is failure for hid_t, herr_t, htri_t, ssize_t alike.
  hid_t id(hid_t v, const char* func) const {
    if (v < 0) fail_hdf5(func);
    return v;
  }
  void ok(herr_t r, const char* func) const {
    if (r < 0) fail_hdf5(func);
  }
  bool tri(htri_t r, const char* func) const {
    if (r < 0) fail_hdf5(func);
    return r > 0;
  }
  template <typename I>
  I count(I r, const char* func) const {
    if (r < 0) fail_hdf5(func);
    return r;
  }
};

// ---- types ---------------------------------------------------------------------------

template <typename T>
struct Traits;
template <>
struct Traits<double> {
  static hid_t mem() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
  static constexpr H5T_class_t kClass = H5T_FLOAT;
  static constexpr const char* kName = "double";
};
template <>
struct Traits<std::int32_t> {
  static hid_t mem() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
  static constexpr const char* kName = "int32";
};
template <>
struct Traits<std::int64_t> {
  static hid_t mem() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
  static constexpr const char* kName = "int64";
};
template <>
struct Traits<std::uint8_t> {
  static hid_t mem() { return H5T_NATIVE_UINT8; }
  static hid_t file() { return H5T_STD_U8LE; }
  static constexpr H5T_class_t kClass = H5T_INTEGER;
  static constexpr const char* kName = "uint8";
};

const char* class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER: return "integer";
    case H5T_FLOAT: return "float";
    case H5T_STRING: return "string";
    case H5T_COMPOUND: return "compound";
    case H5T_ENUM: return "enum";
    case H5T_ARRAY: return "array";
    case H5T_VLEN: return "vlen";
    case H5T_BITFIELD: return "bitfield";
    case H5T_OPAQUE: return "opaque";
    case H5T_REFERENCE: return "reference";
    case H5T_TIME: return "time";
    default: return "unknown";
  }
}

struct IntegerInfo {
  bool is_signed = false;
  std::size_t size = 0;
};

// True if every value of integer type `from` is a value of integer type `to`.
bool integer_fits(IntegerInfo from, IntegerInfo to) {
  if (from.is_signed == to.is_signed) return from.size <= to.size;
  if (!from.is_signed && to.is_signed) return from.size < to.size;
  return false;  // signed into unsigned: negative values do not fit
}

IntegerInfo integer_info(hid_t type, const Ctx& c) {
  const H5T_sign_t sign = H5Tget_sign(type);
  if (sign == H5T_SGN_ERROR) c.fail_hdf5("H5Tget_sign");
  const std::size_t size = H5Tget_size(type);
  if (size == 0) c.fail_hdf5("H5Tget_size");
  return {sign != H5T_SGN_NONE, size};
}

H5T_class_t type_class(hid_t type, const Ctx& c) {
  const H5T_class_t cls = H5Tget_class(type);
  if (cls == H5T_NO_CLASS) c.fail_hdf5("H5Tget_class");
  return cls;
}

// Checks that data of stored type `stored` converts to and from T without loss.
// to_memory: reading (stored → T); otherwise writing (T → stored).
template <typename T>
void check_numeric_type(hid_t stored, bool to_memory, const char* func, const Ctx& c) {
  const H5T_class_t cls = type_class(stored, c);
  if (cls != Traits<T>::kClass)
    c.fail(func, std::string("stored type is ") + class_name(cls) + ", not " +
                     class_name(Traits<T>::kClass) + " as " + Traits<T>::kName + " needs");
  if constexpr (Traits<T>::kClass == H5T_INTEGER) {
    const IntegerInfo s = integer_info(stored, c);
    const IntegerInfo t{std::is_signed_v<T>, sizeof(T)};
    const bool fits = to_memory ? integer_fits(s, t) : integer_fits(t, s);
    if (!fits)
      c.fail(func, std::string("stored ") + (s.is_signed ? "int" : "uint") +
                       std::to_string(8 * s.size) + " and " + Traits<T>::kName +
                       " do not convert without loss");
  }
}

ElementType element_type_of(hid_t type, const Ctx& c) {
  const H5T_class_t cls = type_class(type, c);
  if (cls == H5T_STRING) return ElementType::kString;
  if (cls == H5T_FLOAT) return H5Tget_size(type) == 8 ? ElementType::kDouble : ElementType::kOther;
  if (cls != H5T_INTEGER) return ElementType::kOther;
  const IntegerInfo i = integer_info(type, c);
  if (i.is_signed && i.size == 4) return ElementType::kInt32;
  if (i.is_signed && i.size == 8) return ElementType::kInt64;
  if (!i.is_signed && i.size == 1) return ElementType::kUInt8;
  return ElementType::kOther;
}

// ---- strings -------------------------------------------------------------------------

// A UTF-8 string type: variable-length, or fixed of `size` bytes, NUL-padded.
DatatypeId string_type(StringKind kind, std::size_t size, const Ctx& c) {
  DatatypeId t(c.id(H5Tcopy(H5T_C_S1), "H5Tcopy"));
  if (kind == StringKind::kVariable) {
    c.ok(H5Tset_size(t.get(), H5T_VARIABLE), "H5Tset_size");
  } else {
    c.ok(H5Tset_size(t.get(), std::max<std::size_t>(size, 1)), "H5Tset_size");
    c.ok(H5Tset_strpad(t.get(), H5T_STR_NULLPAD), "H5Tset_strpad");
  }
  c.ok(H5Tset_cset(t.get(), H5T_CSET_UTF8), "H5Tset_cset");
  return t;
}

std::size_t max_length(const std::vector<std::string>& v) {
  std::size_t m = 0;
  for (const auto& s : v) m = std::max(m, s.size());
  return m;
}

DatatypeId string_type_for(const std::vector<std::string>& values, StringKind kind, const Ctx& c) {
  return string_type(kind, max_length(values), c);
}

// Strings laid out for a write with memory type `type`: pointers (variable-length) or a
// NUL-padded block (fixed).
struct StringBuffer {
  std::vector<const char*> ptrs;
  std::vector<char> block;
  bool variable = true;
  const void* data() const {
    return variable ? static_cast<const void*>(ptrs.data()) : static_cast<const void*>(block.data());
  }
};

StringBuffer string_buffer(const std::vector<std::string>& values, hid_t type, const Ctx& c) {
  for (const auto& s : values)
    if (s.find('\0') != std::string::npos) c.fail("write strings", "a string contains a NUL character");
  StringBuffer b;
  b.variable = c.tri(H5Tis_variable_str(type), "H5Tis_variable_str");
  if (b.variable) {
    b.ptrs.reserve(values.size() + 1);
    for (const auto& s : values) b.ptrs.push_back(s.c_str());
    if (b.ptrs.empty()) b.ptrs.push_back("");  // never hand HDF5 a null buffer
  } else {
    const std::size_t size = H5Tget_size(type);
    if (size == 0) c.fail_hdf5("H5Tget_size");
    b.block.assign(std::max<std::size_t>(values.size() * size, 1), '\0');
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (values[i].size() > size)
        c.fail("write strings", "a string of " + std::to_string(values[i].size()) +
                                    " bytes does not fit the fixed size " + std::to_string(size));
      std::memcpy(b.block.data() + i * size, values[i].data(), values[i].size());
    }
  }
  return b;
}

herr_t reclaim(hid_t type, hid_t space, void* buf) {
#if H5_VERSION_GE(1, 12, 0)
  return H5Treclaim(type, space, H5P_DEFAULT, buf);
#else
  return H5Dvlen_reclaim(type, space, H5P_DEFAULT, buf);
#endif
}

// Reads the n strings of an attribute or dataset with stored type ftype and dataspace space;
// read(memtype, buf) performs the H5Aread or H5Dread named func.
template <typename ReadFn>
std::vector<std::string> read_string_values(hid_t ftype, hid_t space, std::size_t n, ReadFn read,
                                            const char* func, const Ctx& c) {
  const H5T_class_t cls = type_class(ftype, c);
  if (cls != H5T_STRING) c.fail(func, std::string("stored type is ") + class_name(cls) + ", not string");
  const H5T_cset_t cset = H5Tget_cset(ftype);
  if (cset == H5T_CSET_ERROR) c.fail_hdf5("H5Tget_cset");
  std::vector<std::string> out;
  out.reserve(n);
  if (c.tri(H5Tis_variable_str(ftype), "H5Tis_variable_str")) {
    DatatypeId mem(c.id(H5Tcopy(H5T_C_S1), "H5Tcopy"));
    c.ok(H5Tset_size(mem.get(), H5T_VARIABLE), "H5Tset_size");
    c.ok(H5Tset_cset(mem.get(), cset), "H5Tset_cset");
    if (n == 0) return out;
    std::vector<char*> ptrs(n, nullptr);
    c.ok(read(mem.get(), ptrs.data()), func);
    for (std::size_t i = 0; i < n; ++i) out.emplace_back(ptrs[i] ? ptrs[i] : "");
    c.ok(reclaim(mem.get(), space, ptrs.data()), "H5Dvlen_reclaim");
  } else {
    const std::size_t size = H5Tget_size(ftype);
    if (size == 0) c.fail_hdf5("H5Tget_size");
    const H5T_str_t pad = H5Tget_strpad(ftype);
    if (pad == H5T_STR_ERROR) c.fail_hdf5("H5Tget_strpad");
    DatatypeId mem(c.id(H5Tcopy(ftype), "H5Tcopy"));
    if (n == 0) return out;
    std::vector<char> block(n * size, '\0');
    c.ok(read(mem.get(), block.data()), func);
    for (std::size_t i = 0; i < n; ++i) {
      const char* p = block.data() + i * size;
      std::size_t len = 0;
      while (len < size && p[len] != '\0') ++len;
      if (pad == H5T_STR_SPACEPAD)
        while (len > 0 && p[len - 1] == ' ') --len;
      out.emplace_back(p, len);
    }
  }
  return out;
}

std::size_t npoints(hid_t space, const Ctx& c) {
  return static_cast<std::size_t>(c.count(H5Sget_simple_extent_npoints(space), "H5Sget_simple_extent_npoints"));
}

std::vector<hsize_t> dims_of(hid_t space, const Ctx& c) {
  const int nd = c.count(H5Sget_simple_extent_ndims(space), "H5Sget_simple_extent_ndims");
  std::vector<hsize_t> dims(static_cast<std::size_t>(nd));
  if (nd > 0) c.count(H5Sget_simple_extent_dims(space, dims.data(), nullptr), "H5Sget_simple_extent_dims");
  return dims;
}

// Link creation: make missing intermediate groups, UTF-8 names.
PropertyListId link_create_plist(const Ctx& c) {
  PropertyListId p(c.id(H5Pcreate(H5P_LINK_CREATE), "H5Pcreate"));
  c.ok(H5Pset_create_intermediate_group(p.get(), 1), "H5Pset_create_intermediate_group");
  c.ok(H5Pset_char_encoding(p.get(), H5T_CSET_UTF8), "H5Pset_char_encoding");
  return p;
}

void check_deflate(int level, const Ctx& c) {
  if (level < 0 || level > 9) c.fail("deflate", "level " + std::to_string(level) + " is not in 0..9");
  if (level > 0 && !c.tri(H5Zfilter_avail(H5Z_FILTER_DEFLATE), "H5Zfilter_avail"))
    c.fail("deflate", "the HDF5 library has no deflate filter");
}

// ---- attributes ----------------------------------------------------------------------

void write_attribute(hid_t obj, const std::string& name, hid_t ftype, hid_t space, hid_t mtype,
                     const void* buf, const Ctx& c) {
  if (c.tri(H5Aexists(obj, name.c_str()), "H5Aexists")) c.ok(H5Adelete(obj, name.c_str()), "H5Adelete");
  AttributeId a(c.id(H5Acreate2(obj, name.c_str(), ftype, space, H5P_DEFAULT, H5P_DEFAULT), "H5Acreate2"));
  c.ok(H5Awrite(a.get(), mtype, buf), "H5Awrite");
  c.ok(a.close(), "H5Aclose");
}

struct OpenAttribute {
  AttributeId attr;
  DatatypeId type;
  DataspaceId space;
  std::size_t n = 0;
};

OpenAttribute open_attribute(hid_t obj, const std::string& name, const Ctx& c) {
  OpenAttribute a;
  a.attr = AttributeId(c.id(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "H5Aopen"));
  a.type = DatatypeId(c.id(H5Aget_type(a.attr.get()), "H5Aget_type"));
  a.space = DataspaceId(c.id(H5Aget_space(a.attr.get()), "H5Aget_space"));
  a.n = npoints(a.space.get(), c);
  return a;
}

herr_t collect_attr_name(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

herr_t collect_link_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

}  // namespace

// ---- Object --------------------------------------------------------------------------

std::string Object::child_path(const std::string& name) const {
  if (name.empty()) return path_;
  if (name[0] == '/') return name;
  return path_ == "/" || path_.empty() ? "/" + name : path_ + "/" + name;
}

void Object::write_attr_double(const std::string& name, double value) {
  quiet_hdf5();
  const Ctx c{file_path_, path_, name};
  DataspaceId s(c.id(H5Screate(H5S_SCALAR), "H5Screate"));
  write_attribute(id(), name, H5T_IEEE_F64LE, s.get(), H5T_NATIVE_DOUBLE, &value, c);
}

void Object::write_attr_int64(const std::string& name, std::int64_t value) {
  quiet_hdf5();
  const Ctx c{file_path_, path_, name};
  DataspaceId s(c.id(H5Screate(H5S_SCALAR), "H5Screate"));
  write_attribute(id(), name, H5T_STD_I64LE, s.get(), H5T_NATIVE_INT64, &value, c);
}

void Object::write_attr_string(const std::string& name, const std::string& value, StringKind kind) {
  quiet_hdf5();
  const Ctx c{file_path_, path_, name};
  const std::vector<std::string> values{value};
  DatatypeId t = string_type_for(values, kind, c);
  const StringBuffer b = string_buffer(values, t.get(), c);
  DataspaceId s(c.id(H5Screate(H5S_SCALAR), "H5Screate"));
  write_attribute(id(), name, t.get(), s.get(), t.get(), b.data(), c);
}

void Object::write_attr_strings(const std::string& name, const std::vector<std::string>& values,
                                StringKind kind) {
  quiet_hdf5();
  const Ctx c{file_path_, path_, name};
  DatatypeId t = string_type_for(values, kind, c);
  const StringBuffer b = string_buffer(values, t.get(), c);
  const hsize_t n = values.size();
  DataspaceId s(c.id(H5Screate_simple(1, &n, nullptr), "H5Screate_simple"));
  write_attribute(id(), name, t.get(), s.get(), t.get(), b.data(), c);
}

double Object::read_attr_double(const std::string& name) const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, name};
  OpenAttribute a = open_attribute(id(), name, c);
  const H5T_class_t cls = type_class(a.type.get(), c);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER)
    c.fail("read_attr_double", std::string("stored type is ") + class_name(cls) + ", not a number");
  if (a.n != 1) c.fail("read_attr_double", "attribute holds " + std::to_string(a.n) + " values, not 1");
  double v = 0.0;
  c.ok(H5Aread(a.attr.get(), H5T_NATIVE_DOUBLE, &v), "H5Aread");
  return v;
}

std::int64_t Object::read_attr_int64(const std::string& name) const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, name};
  OpenAttribute a = open_attribute(id(), name, c);
  check_numeric_type<std::int64_t>(a.type.get(), true, "read_attr_int64", c);
  if (a.n != 1) c.fail("read_attr_int64", "attribute holds " + std::to_string(a.n) + " values, not 1");
  std::int64_t v = 0;
  c.ok(H5Aread(a.attr.get(), H5T_NATIVE_INT64, &v), "H5Aread");
  return v;
}

std::vector<std::string> Object::read_attr_strings(const std::string& name) const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, name};
  OpenAttribute a = open_attribute(id(), name, c);
  const hid_t attr = a.attr.get();
  return read_string_values(
      a.type.get(), a.space.get(), a.n, [attr](hid_t mem, void* buf) { return H5Aread(attr, mem, buf); },
      "H5Aread", c);
}

std::string Object::read_attr_string(const std::string& name) const {
  std::vector<std::string> v = read_attr_strings(name);
  if (v.size() != 1)
    Ctx{file_path_, path_, name}.fail("read_attr_string",
                                     "attribute holds " + std::to_string(v.size()) + " strings, not 1");
  return std::move(v[0]);
}

bool Object::has_attr(const std::string& name) const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, name};
  return c.tri(H5Aexists(id(), name.c_str()), "H5Aexists");
}

void Object::delete_attr(const std::string& name) {
  quiet_hdf5();
  const Ctx c{file_path_, path_, name};
  c.ok(H5Adelete(id(), name.c_str()), "H5Adelete");
}

std::vector<std::string> Object::attr_names() const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  std::vector<std::string> names;
  hsize_t idx = 0;
  c.ok(H5Aiterate2(id(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr_name, &names), "H5Aiterate2");
  return names;
}

void Object::flush() {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  c.ok(H5Fflush(id(), H5F_SCOPE_GLOBAL), "H5Fflush");
}

// ---- Dataset -------------------------------------------------------------------------

std::vector<hsize_t> Dataset::shape() const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  DataspaceId s(c.id(H5Dget_space(id()), "H5Dget_space"));
  return dims_of(s.get(), c);
}

int Dataset::rank() const { return static_cast<int>(shape().size()); }

std::size_t Dataset::size() const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  DataspaceId s(c.id(H5Dget_space(id()), "H5Dget_space"));
  return npoints(s.get(), c);
}

ElementType Dataset::element_type() const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  DatatypeId t(c.id(H5Dget_type(id()), "H5Dget_type"));
  return element_type_of(t.get(), c);
}

template <typename T>
Array<T> Dataset::read() const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  DatatypeId t(c.id(H5Dget_type(id()), "H5Dget_type"));
  check_numeric_type<T>(t.get(), true, "read", c);
  DataspaceId s(c.id(H5Dget_space(id()), "H5Dget_space"));
  Array<T> a;
  a.shape = dims_of(s.get(), c);
  a.data.resize(npoints(s.get(), c));
  if (!a.data.empty())
    c.ok(H5Dread(id(), Traits<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, a.data.data()), "H5Dread");
  return a;
}

std::vector<std::string> Dataset::read_strings() const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  DatatypeId t(c.id(H5Dget_type(id()), "H5Dget_type"));
  DataspaceId s(c.id(H5Dget_space(id()), "H5Dget_space"));
  const hid_t d = id();
  return read_string_values(
      t.get(), s.get(), npoints(s.get(), c),
      [d](hid_t mem, void* buf) { return H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); },
      "H5Dread", c);
}

namespace {
// Grows 1-D dataset d by n and returns the file space with the new elements selected.
DataspaceId extend_1d(hid_t d, hsize_t n, const Ctx& c) {
  DataspaceId s(c.id(H5Dget_space(d), "H5Dget_space"));
  const int nd = c.count(H5Sget_simple_extent_ndims(s.get()), "H5Sget_simple_extent_ndims");
  if (nd != 1) c.fail("append", "dataset has rank " + std::to_string(nd) + ", append needs rank 1");
  hsize_t cur = 0, max = 0;
  c.count(H5Sget_simple_extent_dims(s.get(), &cur, &max), "H5Sget_simple_extent_dims");
  if (max != H5S_UNLIMITED && cur + n > max)
    c.fail("append", "dataset is not extendable (create it with create_extendable)");
  const hsize_t size = cur + n;
  c.ok(H5Dset_extent(d, &size), "H5Dset_extent");
  DataspaceId fs(c.id(H5Dget_space(d), "H5Dget_space"));
  c.ok(H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, &cur, nullptr, &n, nullptr), "H5Sselect_hyperslab");
  return fs;
}
}  // namespace

template <typename T>
void Dataset::append(const T* data, std::size_t n) {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  if (n == 0) return;
  if (data == nullptr) c.fail("append", "null data for " + std::to_string(n) + " elements");
  DatatypeId t(c.id(H5Dget_type(id()), "H5Dget_type"));
  check_numeric_type<T>(t.get(), false, "append", c);
  const hsize_t count = n;
  DataspaceId fs = extend_1d(id(), count, c);
  DataspaceId ms(c.id(H5Screate_simple(1, &count, nullptr), "H5Screate_simple"));
  c.ok(H5Dwrite(id(), Traits<T>::mem(), ms.get(), fs.get(), H5P_DEFAULT, data), "H5Dwrite");
}

void Dataset::append_strings(const std::vector<std::string>& values) {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  if (values.empty()) return;
  DatatypeId ft(c.id(H5Dget_type(id()), "H5Dget_type"));
  const H5T_class_t cls = type_class(ft.get(), c);
  if (cls != H5T_STRING) c.fail("append_strings", std::string("stored type is ") + class_name(cls) + ", not string");
  // the memory type: the stored one (fixed) or a variable-length type of the same character set
  DatatypeId mem;
  if (c.tri(H5Tis_variable_str(ft.get()), "H5Tis_variable_str")) {
    const H5T_cset_t cset = H5Tget_cset(ft.get());
    if (cset == H5T_CSET_ERROR) c.fail_hdf5("H5Tget_cset");
    mem = string_type(StringKind::kVariable, 0, c);
    c.ok(H5Tset_cset(mem.get(), cset), "H5Tset_cset");
  } else {
    mem = DatatypeId(c.id(H5Tcopy(ft.get()), "H5Tcopy"));
  }
  const StringBuffer b = string_buffer(values, mem.get(), c);
  const hsize_t count = values.size();
  DataspaceId fs = extend_1d(id(), count, c);
  DataspaceId ms(c.id(H5Screate_simple(1, &count, nullptr), "H5Screate_simple"));
  c.ok(H5Dwrite(id(), mem.get(), ms.get(), fs.get(), H5P_DEFAULT, b.data()), "H5Dwrite");
}

void Dataset::set_columns(const std::vector<std::string>& names) {
  const std::vector<hsize_t> sh = shape();
  if (sh.size() < 2 || sh[1] != names.size())
    Ctx{file_path_, path_, "columns"}.fail(
        "set_columns", std::to_string(names.size()) + " names given for axis 1 of a dataset of rank " +
                           std::to_string(sh.size()) +
                           (sh.size() >= 2 ? " with " + std::to_string(sh[1]) + " columns" : std::string()));
  write_attr_strings("columns", names);
}

std::vector<std::string> Dataset::columns() const {
  std::vector<std::string> v = read_attr_strings("columns");
  if (v.size() == 1 && v[0].find(',') != std::string::npos) return split_list(v[0]);
  return v;
}

void Dataset::describe(const std::string& units, const std::vector<std::string>& dims,
                       const std::vector<std::string>& columns,
                       const std::vector<std::string>& components) {
  set_units(units);
  const std::vector<hsize_t> sh = shape();
  if (!dims.empty()) {
    if (dims.size() != sh.size())
      Ctx{file_path_, path_, "dims"}.fail("describe", std::to_string(dims.size()) +
                                                          " axis names for a dataset of rank " +
                                                          std::to_string(sh.size()));
    write_attr_strings("dims", dims);
  }
  if (!columns.empty()) set_columns(columns);
  if (!components.empty()) {
    if (sh.size() != 3 || sh[2] != components.size())
      Ctx{file_path_, path_, "components"}.fail(
          "describe", std::to_string(components.size()) + " names given for axis 2 of a dataset of rank " +
                          std::to_string(sh.size()));
    write_attr_strings("components", components);
  }
}

// ---- Location ------------------------------------------------------------------------

Group Location::create_group(const std::string& name) {
  quiet_hdf5();
  const std::string path = child_path(name);
  const Ctx c{file_path_, path, ""};
  PropertyListId lcpl = link_create_plist(c);
  GroupId g(c.id(H5Gcreate2(id(), name.c_str(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT), "H5Gcreate2"));
  return Group(std::move(g), file_path_, path);
}

Group Location::open_group(const std::string& name) const {
  quiet_hdf5();
  const std::string path = child_path(name);
  const Ctx c{file_path_, path, ""};
  GroupId g(c.id(H5Gopen2(id(), name.empty() ? "." : name.c_str(), H5P_DEFAULT), "H5Gopen2"));
  return Group(std::move(g), file_path_, path);
}

Group Location::require_group(const std::string& name) {
  return exists(name) ? open_group(name) : create_group(name);
}

bool Location::exists(const std::string& name) const {
  quiet_hdf5();
  const Ctx c{file_path_, child_path(name), ""};
  const bool absolute = !name.empty() && name[0] == '/';
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t end = name.find('/', start);
    parts.push_back(name.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  std::string prefix;
  bool any = false;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].empty() || parts[i] == ".") continue;
    if (any) {
      // the previous part must be a group for this one to be looked up in it
      ObjectId o(c.id(H5Oopen(id(), prefix.c_str(), H5P_DEFAULT), "H5Oopen"));
      const H5I_type_t type = H5Iget_type(o.get());
      if (type == H5I_BADID) c.fail_hdf5("H5Iget_type");
      if (type != H5I_GROUP) return false;
    }
    prefix = any ? prefix + "/" + parts[i] : (absolute ? "/" : "") + parts[i];
    any = true;
    if (!c.tri(H5Lexists(id(), prefix.c_str(), H5P_DEFAULT), "H5Lexists")) return false;
  }
  if (!any) return true;  // "", "/" or "." name this location itself
  return c.tri(H5Oexists_by_name(id(), prefix.c_str(), H5P_DEFAULT), "H5Oexists_by_name");
}

std::vector<std::string> Location::children() const {
  quiet_hdf5();
  const Ctx c{file_path_, path_, ""};
  std::vector<std::string> names;
  hsize_t idx = 0;
  c.ok(H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_link_name, &names), "H5Literate");
  return names;
}

void Location::remove(const std::string& name) {
  quiet_hdf5();
  const Ctx c{file_path_, child_path(name), ""};
  c.ok(H5Ldelete(id(), name.c_str(), H5P_DEFAULT), "H5Ldelete");
}

template <typename T>
Dataset Location::write_array(const std::string& name, const T* data, const std::vector<hsize_t>& shape,
                              const ArrayOptions& options) {
  quiet_hdf5();
  const std::string path = child_path(name);
  const Ctx c{file_path_, path, ""};
  if (shape.empty() || shape.size() > 3)
    c.fail("write_array", "rank " + std::to_string(shape.size()) + " is not in 1..3");
  hsize_t n = 1;
  for (hsize_t d : shape) n *= d;
  if (n > 0 && data == nullptr) c.fail("write_array", "null data for " + std::to_string(n) + " elements");
  check_deflate(options.deflate_level, c);
  DataspaceId space(c.id(H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr),
                         "H5Screate_simple"));
  PropertyListId lcpl = link_create_plist(c);
  PropertyListId dcpl(c.id(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"));
  if (options.deflate_level > 0 && n > 0) {
    // chunks of whole rows, about 64 Ki elements each
    std::vector<hsize_t> chunk = shape;
    const hsize_t row = n / shape[0];
    chunk[0] = std::clamp<hsize_t>(65536 / std::max<hsize_t>(row, 1), 1, shape[0]);
    c.ok(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), "H5Pset_chunk");
    c.ok(H5Pset_shuffle(dcpl.get()), "H5Pset_shuffle");
    c.ok(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(options.deflate_level)), "H5Pset_deflate");
  }
  DatasetId d(c.id(H5Dcreate2(id(), name.c_str(), Traits<T>::file(), space.get(), lcpl.get(), dcpl.get(),
                              H5P_DEFAULT),
                   "H5Dcreate2"));
  if (n > 0) c.ok(H5Dwrite(d.get(), Traits<T>::mem(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "H5Dwrite");
  return Dataset(std::move(d), file_path_, path);
}

namespace {
Dataset write_string_dataset(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                             StringKind kind, bool scalar, const Ctx& c) {
  DatatypeId t = string_type_for(values, kind, c);
  const StringBuffer b = string_buffer(values, t.get(), c);
  const hsize_t n = values.size();
  DataspaceId space(c.id(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr),
                         scalar ? "H5Screate" : "H5Screate_simple"));
  PropertyListId lcpl = link_create_plist(c);
  DatasetId d(c.id(H5Dcreate2(loc, name.c_str(), t.get(), space.get(), lcpl.get(), H5P_DEFAULT, H5P_DEFAULT),
                   "H5Dcreate2"));
  if (n > 0) c.ok(H5Dwrite(d.get(), t.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, b.data()), "H5Dwrite");
  return Dataset(std::move(d), c.file, c.object);
}

PropertyListId extendable_plist(hsize_t chunk, int deflate_level, const Ctx& c) {
  if (chunk == 0) c.fail("create_extendable", "chunk size must be at least 1");
  check_deflate(deflate_level, c);
  PropertyListId dcpl(c.id(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"));
  c.ok(H5Pset_chunk(dcpl.get(), 1, &chunk), "H5Pset_chunk");
  if (deflate_level > 0) {
    c.ok(H5Pset_shuffle(dcpl.get()), "H5Pset_shuffle");
    c.ok(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(deflate_level)), "H5Pset_deflate");
  }
  return dcpl;
}

Dataset create_extendable_dataset(hid_t loc, const std::string& name, hid_t ftype, hsize_t chunk,
                                  int deflate_level, const Ctx& c) {
  const hsize_t zero = 0, unlimited = H5S_UNLIMITED;
  DataspaceId space(c.id(H5Screate_simple(1, &zero, &unlimited), "H5Screate_simple"));
  PropertyListId lcpl = link_create_plist(c);
  PropertyListId dcpl = extendable_plist(chunk, deflate_level, c);
  DatasetId d(c.id(H5Dcreate2(loc, name.c_str(), ftype, space.get(), lcpl.get(), dcpl.get(), H5P_DEFAULT),
                   "H5Dcreate2"));
  return Dataset(std::move(d), c.file, c.object);
}
}  // namespace

Dataset Location::write_strings(const std::string& name, const std::vector<std::string>& values,
                                StringKind kind) {
  quiet_hdf5();
  return write_string_dataset(id(), name, values, kind, false, Ctx{file_path_, child_path(name), ""});
}

Dataset Location::write_string(const std::string& name, const std::string& value, StringKind kind) {
  quiet_hdf5();
  return write_string_dataset(id(), name, {value}, kind, true, Ctx{file_path_, child_path(name), ""});
}

template <typename T>
Dataset Location::create_extendable(const std::string& name, hsize_t chunk_elements, int deflate_level) {
  quiet_hdf5();
  const Ctx c{file_path_, child_path(name), ""};
  return create_extendable_dataset(id(), name, Traits<T>::file(), chunk_elements, deflate_level, c);
}

Dataset Location::create_extendable_strings(const std::string& name, hsize_t chunk_elements) {
  quiet_hdf5();
  const Ctx c{file_path_, child_path(name), ""};
  DatatypeId t = string_type(StringKind::kVariable, 0, c);
  return create_extendable_dataset(id(), name, t.get(), chunk_elements, 0, c);
}

Dataset Location::open_dataset(const std::string& name) const {
  quiet_hdf5();
  const std::string path = child_path(name);
  const Ctx c{file_path_, path, ""};
  DatasetId d(c.id(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "H5Dopen2"));
  return Dataset(std::move(d), file_path_, path);
}

// ---- File ----------------------------------------------------------------------------

File::File(const std::string& path, FileMode mode) : Location(path, "/"), mode_(mode) {
  quiet_hdf5();
  const Ctx c{path, "/", ""};
  PropertyListId fapl(c.id(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
#if H5_VERSION_GE(1, 10, 7)
  // lock as usual, but do not fail on file systems without locking support (some NFS)
  c.ok(H5Pset_file_locking(fapl.get(), 1, 1), "H5Pset_file_locking");
#endif
  if (mode == FileMode::kCreateTruncate || mode == FileMode::kCreateExclusive) {
    // HDF5 opens a device or a pipe (e.g. /dev/null) as if it were a file, fails later, and
    // 1.10 then crashes in its exit handler with the half-closed file: refuse it here
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st) &&
        !std::filesystem::is_directory(st))
      c.fail("H5Fcreate", "'" + path + "' exists and is not a regular file (a device, pipe or socket)");
  }
  switch (mode) {
    case FileMode::kCreateTruncate:
      id_ = FileId(c.id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "H5Fcreate"));
      break;
    case FileMode::kCreateExclusive:
      id_ = FileId(c.id(H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, fapl.get()), "H5Fcreate"));
      break;
    case FileMode::kReadOnly:
      id_ = FileId(c.id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), "H5Fopen"));
      break;
    case FileMode::kReadWrite:
      id_ = FileId(c.id(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.get()), "H5Fopen"));
      break;
  }
}

void File::close() {
  const Ctx c{file_path_, "/", ""};
  if (id_.close() < 0) c.fail_hdf5("H5Fclose");
}

File File::in_memory(const std::string& name) {
  quiet_hdf5();
  const Ctx c{name, "/", ""};
  PropertyListId fapl(c.id(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
  c.ok(H5Pset_fapl_core(fapl.get(), 1 << 20, /*backing_store=*/0), "H5Pset_fapl_core");
  File f;
  f.file_path_ = name;
  f.path_ = "/";
  f.mode_ = FileMode::kCreateTruncate;
  f.id_ = FileId(c.id(H5Fcreate(name.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), "H5Fcreate"));
  return f;
}

std::string File::image() const {
  const Ctx c{file_path_, "/", ""};
  c.ok(H5Fflush(id(), H5F_SCOPE_GLOBAL), "H5Fflush");
  const ssize_t n = H5Fget_file_image(id(), nullptr, 0);
  if (n < 0) c.fail_hdf5("H5Fget_file_image");
  std::string bytes(static_cast<std::size_t>(n), '\0');
  if (H5Fget_file_image(id(), bytes.data(), bytes.size()) != n) c.fail_hdf5("H5Fget_file_image");
  return bytes;
}

bool File::is_hdf5(const std::string& path) {
  quiet_hdf5();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return false;
#if H5_VERSION_GE(1, 12, 0)
  const htri_t r = H5Fis_accessible(path.c_str(), H5P_DEFAULT);
#else
  const htri_t r = H5Fis_hdf5(path.c_str());
#endif
  if (r < 0) (void)H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

std::size_t open_id_count() {
  quiet_hdf5();
  const ssize_t n = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (n < 0) Ctx{"(all files)", "/", ""}.fail_hdf5("H5Fget_obj_count");
  return static_cast<std::size_t>(n);
}

// ---- explicit instantiations ---------------------------------------------------------

#define BIPED_STORE_INSTANTIATE(T)                                                                     \
  template Array<T> Dataset::read<T>() const;                                                          \
  template void Dataset::append<T>(const T*, std::size_t);                                             \
  template Dataset Location::write_array<T>(const std::string&, const T*, const std::vector<hsize_t>&, \
                                            const ArrayOptions&);                                      \
  template Dataset Location::create_extendable<T>(const std::string&, hsize_t, int);

BIPED_STORE_INSTANTIATE(double)
BIPED_STORE_INSTANTIATE(std::int32_t)
BIPED_STORE_INSTANTIATE(std::int64_t)
BIPED_STORE_INSTANTIATE(std::uint8_t)
#undef BIPED_STORE_INSTANTIATE

}  // namespace biped::store
