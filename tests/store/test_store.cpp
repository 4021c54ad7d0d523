// The HDF5 layer (store/hdf5.hpp): round trips of every type and shape, bit for bit;
// files, groups, extendable datasets; errors as StoreError with the path and nothing on
// stderr; no HDF5 id left open after every test (checked in TearDown).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <thread>

#include "store/hdf5.hpp"

namespace fs = std::filesystem;
using namespace biped::store;

namespace {

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("biped_store_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    EXPECT_EQ(open_id_count(), 0u) << "HDF5 ids left open";
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

using StoreRoundTrip = StoreTest;
using StoreFile = StoreTest;
using StoreGroup = StoreTest;
using StoreExtendable = StoreTest;
using StoreErrors = StoreTest;

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

double nan_with_payload() {
  std::uint64_t bits = 0x7ff8dead'beef1234ULL;
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

// n values of T that exercise the edges of the type.
template <typename T>
std::vector<T> values(std::size_t n) {
  std::vector<T> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<T>(i * 7 + 3);
  if constexpr (std::is_same_v<T, double>) {
    const double special[] = {-0.0, std::numeric_limits<double>::infinity(), nan_with_payload(),
                              std::numeric_limits<double>::denorm_min(), 0.1, -1e300};
    for (std::size_t i = 0; i < n && i < 6; ++i) v[i] = special[i];
  } else {
    if (n > 0) v[0] = std::numeric_limits<T>::min();
    if (n > 1) v[1] = std::numeric_limits<T>::max();
  }
  return v;
}

template <typename T>
void round_trip_all_ranks(const std::string& file, ElementType expected) {
  const std::vector<std::vector<hsize_t>> shapes = {{7}, {3, 5}, {2, 3, 4}, {1}, {1, 1, 1}};
  {
    File f(file, FileMode::kCreateTruncate);
    for (std::size_t s = 0; s < shapes.size(); ++s) {
      hsize_t n = 1;
      for (hsize_t d : shapes[s]) n *= d;
      f.write_array("a" + std::to_string(s), values<T>(n), shapes[s]);
    }
  }
  File f(file, FileMode::kReadOnly);
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Dataset d = f.open_dataset("a" + std::to_string(s));
    EXPECT_EQ(d.shape(), shapes[s]);
    EXPECT_EQ(d.element_type(), expected);
    const Array<T> a = d.read<T>();
    EXPECT_EQ(a.shape, shapes[s]);
    EXPECT_TRUE(same_bits(a.data, values<T>(a.size()))) << file << " shape " << s;
  }
}

TEST_F(StoreRoundTrip, NumericArraysOfEveryTypeAndRank) {
  round_trip_all_ranks<double>(path("double.h5"), ElementType::kDouble);
  round_trip_all_ranks<std::int32_t>(path("int32.h5"), ElementType::kInt32);
  round_trip_all_ranks<std::int64_t>(path("int64.h5"), ElementType::kInt64);
  round_trip_all_ranks<std::uint8_t>(path("uint8.h5"), ElementType::kUInt8);
}

TEST_F(StoreRoundTrip, EmptyArrays) {
  {
    File f(path("empty.h5"), FileMode::kCreateTruncate);
    f.write_vector("e1", std::vector<double>{});
    f.write_array("e2", std::vector<std::int32_t>{}, {0, 9});
    f.write_strings("e3", {});
  }
  File f(path("empty.h5"), FileMode::kReadOnly);
  EXPECT_EQ(f.read_array<double>("e1").shape, (std::vector<hsize_t>{0}));
  const Array<std::int32_t> e2 = f.read_array<std::int32_t>("e2");
  EXPECT_EQ(e2.shape, (std::vector<hsize_t>{0, 9}));
  EXPECT_TRUE(e2.data.empty());
  EXPECT_TRUE(f.read_strings("e3").empty());
}

TEST_F(StoreRoundTrip, CompressedArrayReadsBackIdentically) {
  std::vector<double> v(200 * 9);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.01 * static_cast<double>(i));
  {
    File f(path("z.h5"), FileMode::kCreateTruncate);
    f.write_array("z", v, {200, 9}, ArrayOptions{6});
  }
  File f(path("z.h5"), FileMode::kReadOnly);
  EXPECT_TRUE(same_bits(f.read_array<double>("z").data, v));
}

TEST_F(StoreRoundTrip, IntegerReadsWidenButNeverNarrow) {
  {
    File f(path("i.h5"), FileMode::kCreateTruncate);
    f.write_vector("i32", std::vector<std::int32_t>{-5, 7});
    f.write_vector("u8", std::vector<std::uint8_t>{0, 255});
    f.write_vector("i64", std::vector<std::int64_t>{1});
    f.write_vector("d", std::vector<double>{1.5});
  }
  File f(path("i.h5"), FileMode::kReadOnly);
  EXPECT_EQ(f.read_array<std::int64_t>("i32").data, (std::vector<std::int64_t>{-5, 7}));
  EXPECT_EQ(f.read_array<std::int32_t>("u8").data, (std::vector<std::int32_t>{0, 255}));
  EXPECT_THROW(f.read_array<std::int32_t>("i64"), StoreError);
  EXPECT_THROW(f.read_array<std::uint8_t>("i32"), StoreError);
  EXPECT_THROW(f.read_array<std::int64_t>("d"), StoreError);
  EXPECT_THROW(f.read_array<double>("i32"), StoreError);
  EXPECT_THROW(f.read_strings("d"), StoreError);
}

TEST_F(StoreRoundTrip, StringsFixedAndVariableAsAttributesAndDatasets) {
  const std::vector<std::string> words = {"heel_r", "", "ünïcödé ✓", "a longer string, with commas"};
  const std::string big(200 * 1024, 'y');  // past HDF5's 64 KiB limit for attribute headers
  {
    File f(path("s.h5"), FileMode::kCreateTruncate);
    f.write_strings("vlen", words, StringKind::kVariable);
    f.write_strings("fixed", words, StringKind::kFixed);
    f.write_string("scalar_vlen", "one string");
    f.write_string("scalar_fixed", "exactly", StringKind::kFixed);  // fills its size, no NUL
    Group g = f.create_group("g");
    g.write_attr_string("a_vlen", "ünïcödé");
    g.write_attr_string("a_fixed", "fixed text", StringKind::kFixed);
    g.write_attr_string("a_empty", "");
    g.write_attr_strings("list_vlen", words);
    g.write_attr_strings("list_fixed", words, StringKind::kFixed);
    g.write_attr_strings("list_empty", {});
    f.write_attr_string("big", big);
  }
  File f(path("s.h5"), FileMode::kReadOnly);
  EXPECT_EQ(f.read_strings("vlen"), words);
  EXPECT_EQ(f.read_strings("fixed"), words);
  EXPECT_EQ(f.open_dataset("vlen").element_type(), ElementType::kString);
  EXPECT_EQ(f.read_strings("scalar_vlen"), (std::vector<std::string>{"one string"}));
  EXPECT_EQ(f.open_dataset("scalar_vlen").rank(), 0);
  EXPECT_EQ(f.read_strings("scalar_fixed"), (std::vector<std::string>{"exactly"}));
  const Group g = f.open_group("g");
  EXPECT_EQ(g.read_attr_string("a_vlen"), "ünïcödé");
  EXPECT_EQ(g.read_attr_string("a_fixed"), "fixed text");
  EXPECT_EQ(g.read_attr_string("a_empty"), "");
  EXPECT_EQ(g.read_attr_strings("list_vlen"), words);
  EXPECT_EQ(g.read_attr_strings("list_fixed"), words);
  EXPECT_TRUE(g.read_attr_strings("list_empty").empty());
  EXPECT_THROW(g.read_attr_string("list_vlen"), StoreError);  // 4 strings, not 1
  EXPECT_EQ(f.read_attr_string("big"), big);
}

TEST_F(StoreRoundTrip, NulInsideAStringIsRefused) {
  File f(path("nul.h5"), FileMode::kCreateTruncate);
  EXPECT_THROW(f.write_attr_string("x", std::string("a\0b", 3)), StoreError);
  EXPECT_THROW(f.write_strings("x", {std::string("a\0b", 3)}, StringKind::kFixed), StoreError);
}

TEST_F(StoreRoundTrip, ScalarAttributes) {
  const double d = nan_with_payload();
  {
    File f(path("a.h5"), FileMode::kCreateTruncate);
    Dataset ds = f.write_vector("x", std::vector<double>{1.0});
    ds.write_attr_double("nan", d);
    ds.write_attr_double("tiny", std::numeric_limits<double>::denorm_min());
    ds.write_attr_int64("min", std::numeric_limits<std::int64_t>::min());
    ds.write_attr_int64("max", std::numeric_limits<std::int64_t>::max());
    ds.write_attr_string("s", "first");
    ds.write_attr_string("s", "second");  // replaces
    ds.write_attr_int64("gone", 1);
    ds.delete_attr("gone");
    f.write_attr_int64("root_attr", 42);
  }
  File f(path("a.h5"), FileMode::kReadOnly);
  const Dataset ds = f.open_dataset("x");
  const double back = ds.read_attr_double("nan");
  EXPECT_EQ(std::memcmp(&back, &d, sizeof d), 0);
  EXPECT_EQ(ds.read_attr_double("tiny"), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(ds.read_attr_int64("min"), std::numeric_limits<std::int64_t>::min());
  EXPECT_EQ(ds.read_attr_int64("max"), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(ds.read_attr_double("max"), 9223372036854775807.0);  // integer read as double
  EXPECT_THROW(ds.read_attr_int64("tiny"), StoreError);           // double never as integer
  EXPECT_THROW(ds.read_attr_double("s"), StoreError);
  EXPECT_EQ(ds.read_attr_string("s"), "second");
  EXPECT_TRUE(ds.has_attr("s"));
  EXPECT_FALSE(ds.has_attr("gone"));
  EXPECT_EQ(ds.attr_names(), (std::vector<std::string>{"max", "min", "nan", "s", "tiny"}));
  EXPECT_EQ(f.read_attr_int64("root_attr"), 42);
  EXPECT_EQ(f.root().read_attr_int64("root_attr"), 42);  // the file's attributes are the root's
}

TEST_F(StoreRoundTrip, UnitsAndColumns) {
  {
    File f(path("u.h5"), FileMode::kCreateTruncate);
    Dataset q = f.write_array("q", std::vector<double>(6, 0.0), {2, 3});
    q.set_units("m, m, rad");
    q.set_columns({"hip_x", "hip_y", "phi_trunk"});
    EXPECT_THROW(q.set_columns({"a", "b"}), StoreError);  // 2 names for 3 columns
    Dataset g = f.write_array("g", std::vector<double>(12, 0.0), {2, 3, 2});
    g.describe("N", {"sample", "point", "component"}, {"a", "b", "c"}, {"fx", "fy"});
    EXPECT_THROW(g.describe("N", {"sample"}), StoreError);  // 1 axis name for rank 3
    Dataset other = f.write_array("other", std::vector<double>(4, 0.0), {2, 2});
    other.write_attr_string("columns", "left, right");  // as another tool might write it
  }
  File f(path("u.h5"), FileMode::kReadOnly);
  const Dataset q = f.open_dataset("q");
  EXPECT_EQ(q.units(), "m, m, rad");
  EXPECT_EQ(split_list(q.units()), (std::vector<std::string>{"m", "m", "rad"}));
  EXPECT_EQ(q.columns(), (std::vector<std::string>{"hip_x", "hip_y", "phi_trunk"}));
  const Dataset g = f.open_dataset("g");
  EXPECT_EQ(g.read_attr_strings("dims"), (std::vector<std::string>{"sample", "point", "component"}));
  EXPECT_EQ(g.read_attr_strings("components"), (std::vector<std::string>{"fx", "fy"}));
  EXPECT_EQ(f.open_dataset("other").columns(), (std::vector<std::string>{"left", "right"}));
}

TEST_F(StoreFile, ModesCreateTruncateExclusiveReadOnlyReadWrite) {
  const std::string p = path("m.h5");
  EXPECT_FALSE(File::is_hdf5(p));
  {
    File f(p, FileMode::kCreateExclusive);
    f.write_attr_int64("v", 1);
    f.close();
    f.close();  // closing twice is harmless
  }
  EXPECT_TRUE(File::is_hdf5(p));
  EXPECT_THROW({ File again(p, FileMode::kCreateExclusive); }, StoreError);  // exists
  {
    File f(p, FileMode::kReadWrite);
    EXPECT_EQ(f.read_attr_int64("v"), 1);
    f.write_attr_int64("w", 2);
    f.flush();
  }
  {
    File f(p, FileMode::kReadOnly);
    EXPECT_EQ(f.mode(), FileMode::kReadOnly);
    EXPECT_EQ(f.read_attr_int64("w"), 2);
    ::testing::internal::CaptureStderr();
    EXPECT_THROW(f.write_attr_int64("x", 3), StoreError);
    EXPECT_THROW(f.create_group("g"), StoreError);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  }
  {
    File f(p, FileMode::kCreateTruncate);  // replaces the file: the attributes are gone
    EXPECT_FALSE(f.has_attr("v"));
  }
  // a text file is not HDF5
  { std::FILE* t = std::fopen(path("t.txt").c_str(), "w"); std::fputs("hello\n", t); std::fclose(t); }
  EXPECT_FALSE(File::is_hdf5(path("t.txt")));
}

TEST_F(StoreFile, ObjectsOutliveTheirFileObject) {
  Dataset d;
  {
    File f(path("o.h5"), FileMode::kCreateTruncate);
    d = f.write_vector("x", std::vector<std::int64_t>{1, 2, 3});
  }  // the file id is closed; HDF5 keeps the file open for d
  EXPECT_EQ(d.read<std::int64_t>().data, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(d.path(), "/x");
  EXPECT_EQ(d.file_path(), path("o.h5"));
}

TEST_F(StoreGroup, CreateOpenExistsChildrenRemove) {
  {
    File f(path("g.h5"), FileMode::kCreateTruncate);
    Group runs = f.create_group("runs/0");  // intermediate "runs" made on the way
    EXPECT_EQ(runs.path(), "/runs/0");
    runs.write_vector("time", std::vector<double>{0.0, 0.1});
    Group r1 = f.require_group("runs/1");
    Group again = f.require_group("runs/1");
    EXPECT_EQ(again.path(), "/runs/1");
    Group nested = r1.create_group("events");
    EXPECT_EQ(nested.path(), "/runs/1/events");
    EXPECT_THROW(f.create_group("runs/0"), StoreError);  // exists
    f.write_vector("scratch", std::vector<double>{1.0});
    f.remove("scratch");
  }
  File f(path("g.h5"), FileMode::kReadOnly);
  EXPECT_TRUE(f.exists("runs"));
  EXPECT_TRUE(f.exists("/runs/0/time"));
  EXPECT_TRUE(f.exists("runs/1/events"));
  EXPECT_TRUE(f.exists("/"));
  EXPECT_FALSE(f.exists("scratch"));
  EXPECT_FALSE(f.exists("runs/2"));
  EXPECT_FALSE(f.exists("nothing/deeper/still"));
  EXPECT_FALSE(f.exists("runs/0/time/below_a_dataset"));
  const Group runs = f.open_group("runs");
  EXPECT_TRUE(runs.exists("0/time"));
  EXPECT_TRUE(runs.exists("/runs/1"));  // absolute from a group
  EXPECT_EQ(runs.children(), (std::vector<std::string>{"0", "1"}));
  EXPECT_EQ(f.children(), (std::vector<std::string>{"runs"}));
  EXPECT_EQ(f.root().path(), "/");
  EXPECT_EQ(runs.open_dataset("0/time").path(), "/runs/0/time");
  EXPECT_THROW(f.open_group("runs/0/time"), StoreError);  // a dataset, not a group
}

TEST_F(StoreExtendable, AppendInSeveralCallsThenReadWhole) {
  const std::string p = path("x.h5");
  std::vector<double> all_d;
  std::vector<std::int64_t> all_i;
  std::vector<std::string> all_s;
  {
    File f(p, FileMode::kCreateTruncate);
    Group pts = f.create_group("points");
    Dataset d = pts.create_extendable<double>("step_length", 4);
    Dataset i = pts.create_extendable<std::int64_t>("index", 3, 4);  // compressed
    Dataset u = pts.create_extendable<std::uint8_t>("status");
    Dataset s = pts.create_extendable_strings("message", 2);
    d.set_units("m");
    for (int call = 0; call < 5; ++call) {
      std::vector<double> vd;
      std::vector<std::int64_t> vi;
      for (int k = 0; k <= call; ++k) {  // 1, 2, ... 5 elements per call, crossing chunks
        vd.push_back(0.5 + 0.01 * static_cast<double>(all_d.size()));
        vi.push_back(static_cast<std::int64_t>(all_i.size()) * 1000000007LL);
        all_d.push_back(vd.back());
        all_i.push_back(vi.back());
      }
      d.append(vd);
      i.append(vi);
      u.append(std::vector<std::uint8_t>{static_cast<std::uint8_t>(call)});
      const std::vector<std::string> m = {"point " + std::to_string(call)};
      s.append_strings(m);
      all_s.insert(all_s.end(), m.begin(), m.end());
      d.append(static_cast<const double*>(nullptr), 0);  // nothing to add is fine
      f.flush();
    }
    EXPECT_EQ(d.size(), all_d.size());
    // type checks: an int64 table takes int32 (widening), a uint8 table not int32 (narrowing)
    EXPECT_NO_THROW(i.append(std::vector<std::int32_t>{0}));
    all_i.push_back(0);
    EXPECT_THROW(u.append(std::vector<std::int32_t>{1}), StoreError);
    EXPECT_THROW(d.append(std::vector<std::int64_t>{1}), StoreError);
    // a fixed-size dataset does not grow
    Dataset fixed = f.write_vector("fixed", std::vector<double>{1.0});
    EXPECT_THROW(fixed.append(std::vector<double>{2.0}), StoreError);
    Dataset two_d = f.write_array("two_d", std::vector<double>(4, 0.0), {2, 2});
    EXPECT_THROW(two_d.append(std::vector<double>{2.0}), StoreError);
  }
  File f(p, FileMode::kReadOnly);
  const Array<double> d = f.read_array<double>("points/step_length");
  EXPECT_EQ(d.shape, (std::vector<hsize_t>{15}));
  EXPECT_TRUE(same_bits(d.data, all_d));
  EXPECT_EQ(f.read_array<std::int64_t>("points/index").data, all_i);
  EXPECT_EQ(f.read_array<std::uint8_t>("points/status").data, (std::vector<std::uint8_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(f.read_strings("points/message"), all_s);
  EXPECT_EQ(f.open_dataset("points/step_length").units(), "m");
}

TEST_F(StoreExtendable, ReopenReadWriteAndContinue) {
  const std::string p = path("r.h5");
  {
    File f(p, FileMode::kCreateTruncate);
    f.create_extendable<std::int32_t>("t").append(std::vector<std::int32_t>{1, 2});
  }
  {
    File f(p, FileMode::kReadWrite);
    f.open_dataset("t").append(std::vector<std::int32_t>{3});
  }
  File f(p, FileMode::kReadOnly);
  EXPECT_EQ(f.read_array<std::int32_t>("t").data, (std::vector<std::int32_t>{1, 2, 3}));
}

// The message of the StoreError that fn throws ("" if it throws none).
template <typename Fn>
std::string error_of(Fn fn) {
  try {
    fn();
  } catch (const StoreError& e) {
    return e.what();
  }
  return "";
}

TEST_F(StoreErrors, NamePathAndFunctionAndPrintNothing) {
  const std::string missing = path("no_such_file.h5");
  const std::string in_missing_dir = path("no_such_dir/out.h5");
  {
    File f(path("e.h5"), FileMode::kCreateTruncate);
    f.write_vector("x", std::vector<double>{1.0});
    f.create_group("g");
  }
  ::testing::internal::CaptureStderr();
  const std::string e1 = error_of([&] { File f(missing, FileMode::kReadOnly); });
  const std::string e2 = error_of([&] { File f(in_missing_dir, FileMode::kCreateTruncate); });
  const std::string e3 = error_of([&] {
    File f(path("e.h5"), FileMode::kReadOnly);
    f.open_group("g").open_dataset("absent");
  });
  const std::string e4 = error_of([&] {
    File f(path("e.h5"), FileMode::kReadOnly);
    (void)f.open_dataset("x").read_attr_string("units");
  });
  const std::string e5 = error_of([&] {
    File f(path("e.h5"), FileMode::kReadWrite);
    f.write_array("bad", std::vector<double>(16, 0.0), {2, 2, 2, 2});
  });
  // a thread that never used the store before prints nothing either
  std::string e6;
  std::thread t([&] { e6 = error_of([&] { File f(missing, FileMode::kReadWrite); }); });
  t.join();
  const std::string printed = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(printed, "") << "HDF5 printed to stderr";

  EXPECT_NE(e1.find("H5Fopen"), std::string::npos) << e1;
  EXPECT_NE(e1.find(missing), std::string::npos) << e1;
  EXPECT_NE(e1.find("HDF5 error stack"), std::string::npos) << e1;
  EXPECT_NE(e2.find("H5Fcreate"), std::string::npos) << e2;
  EXPECT_NE(e2.find(in_missing_dir), std::string::npos) << e2;
  EXPECT_NE(e3.find("H5Dopen2"), std::string::npos) << e3;
  EXPECT_NE(e3.find("'/g/absent'"), std::string::npos) << e3;
  EXPECT_NE(e3.find(path("e.h5")), std::string::npos) << e3;
  EXPECT_NE(e4.find("attribute 'units' of object '/x'"), std::string::npos) << e4;
  EXPECT_NE(e5.find("rank 4"), std::string::npos) << e5;
  EXPECT_NE(e5.find("'/bad'"), std::string::npos) << e5;
  EXPECT_NE(e6.find(missing), std::string::npos) << e6;
}

TEST_F(StoreErrors, ShapeMismatchOnWrite) {
  File f(path("w.h5"), FileMode::kCreateTruncate);
  EXPECT_THROW(f.write_array("x", std::vector<double>(5, 0.0), {2, 3}), StoreError);
  EXPECT_THROW(f.write_array("y", std::vector<double>{}, std::vector<hsize_t>{}), StoreError);  // rank 0
  EXPECT_THROW(f.write_array("z", std::vector<double>{1.0}, {1}, ArrayOptions{12}), StoreError);
  EXPECT_FALSE(f.exists("x"));
}

TEST_F(StoreErrors, NoIdsLeakWhenCallsThrowMidway) {
  for (int i = 0; i < 3; ++i) {
    EXPECT_THROW(
        {
          File f(path("leak.h5"), FileMode::kCreateTruncate);
          Group g = f.create_group("a/b");
          Dataset d = g.write_vector("v", std::vector<double>{1.0, 2.0});
          d.set_units("m");
          (void)g.open_dataset("missing");
        },
        StoreError);
  }
  EXPECT_EQ(open_id_count(), 0u);
}

TEST(StoreUtil, JoinAndSplit) {
  EXPECT_EQ(join({"m", "m", "rad"}), "m, m, rad");
  EXPECT_EQ(split_list("m, m,rad "), (std::vector<std::string>{"m", "m", "rad"}));
  EXPECT_TRUE(split_list("").empty());
  EXPECT_STREQ(to_string(ElementType::kUInt8), "uint8");
}

}  // namespace
