// The provenance module: SHA-256 against the standard's vectors and sha256sum, the numeric
// environment of this very process (real files, no symbolic links), the JSON round trip, and the
// comparison that `sweep --resume` and the MPI ranks rely on: each kind of difference is named, and
// only the numeric environment is a mere warning.
#include "provenance/provenance.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace hummingbird {
namespace {

namespace fs = std::filesystem;

// A wrong compression step or padding would fail these (FIPS 180-4 examples, and one million 'a').
TEST(Sha256, StandardVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

std::string sha256sum(const std::string& path) {
  std::FILE* p = ::popen(("sha256sum '" + path + "'").c_str(), "r");
  char buf[65] = {};
  const size_t n = p ? std::fread(buf, 1, 64, p) : 0;
  if (p) ::pclose(p);
  return std::string(buf, n);
}

// Around the block and padding boundaries, and over the file reader's 64 KiB buffer.
TEST(Sha256, FilesAgreeWithSha256sum) {
  const std::string path = (fs::temp_directory_path() / "hb_sha256_test.bin").string();
  for (size_t n : {0, 1, 55, 56, 63, 64, 65, 119, 120, 65535, 65536, 200001}) {
    std::string bytes(n, '\0');
    for (size_t i = 0; i < n; ++i) bytes[i] = static_cast<char>((i * 131 + 7) & 0xff);
    std::ofstream(path, std::ios::binary) << bytes;
    EXPECT_EQ(sha256_file(path), sha256sum(path)) << n << " bytes";
    EXPECT_EQ(sha256_file(path), sha256_hex(bytes)) << n << " bytes";
  }
  fs::remove(path);
  EXPECT_EQ(sha256_file(path), "") << "a missing file has no hash";
}

bool real_file(const std::string& path) {
  struct stat st;
  return !path.empty() && ::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
         fs::canonical(path).string() == path;
}

// "major.minor.build": three runs of digits joined by dots. (Not std::regex: GCC 12 warns inside
// <regex> under the sanitizer build's -Werror.)
bool dotted_version(const std::string& v) {
  int parts = 0;
  for (size_t at = 0; at <= v.size(); ++parts) {
    const size_t dot = std::min(v.find('.', at), v.size());
    if (dot == at || v.find_first_not_of("0123456789", at) < dot) return false;
    at = dot + 1;
  }
  return parts == 3;
}

// Every entry of a ", "-joined list of loaded objects is a real file (OpenBLAS's libblas.so.3
// brings libopenblas with it, so there may be two).
bool real_files(const std::string& list) {
  if (list.empty()) return false;
  for (size_t at = 0;;) {
    const size_t comma = list.find(", ", at);
    if (!real_file(list.substr(at, comma == std::string::npos ? std::string::npos : comma - at)))
      return false;
    if (comma == std::string::npos) return true;
    at = comma + 2;
  }
}

// This test links Simbody, whose libSimTKmath needs liblapack.so.3 and libblas.so.3: both must be
// named by their real files (Debian's alternatives resolved), and Simbody must report itself.
TEST(NumericEnvironment, NamesTheLoadedLibrariesByTheirRealFiles) {
  const NumericEnvironment n = numeric_environment();
  EXPECT_TRUE(real_files(n.blas)) << n.blas;
  EXPECT_TRUE(real_files(n.lapack)) << n.lapack;
  EXPECT_EQ(n.lapack_calls, "linked statically");  // The reference copies in this test program.
  EXPECT_EQ(n.blas_calls, "linked statically");
  EXPECT_NE(n.blas.find("blas"), std::string::npos) << n.blas;
  EXPECT_NE(n.lapack.find("lapack"), std::string::npos) << n.lapack;
  EXPECT_TRUE(n.designs == "linked statically" || n.designs == "system LAPACK") << n.designs;
  EXPECT_TRUE(dotted_version(n.simbody.version)) << n.simbody.version;
  EXPECT_TRUE(real_file(n.simbody.library)) << n.simbody.library;
  EXPECT_NE(n.simbody.library.find("libSimTKsimbody"), std::string::npos) << n.simbody.library;
  EXPECT_TRUE(n.simbody.build == "debug" || n.simbody.build == "release") << n.simbody.build;
#ifdef NDEBUG
  EXPECT_TRUE(n.simbody.program_ndebug);
#else
  EXPECT_FALSE(n.simbody.program_ndebug);
#endif
  // The NDEBUG pitfall, as CMake's choice of Simbody must keep it: NDEBUG exactly against a Release
  // Simbody (and its origin says which one was loaded).
  EXPECT_EQ(n.simbody.build == "release", n.simbody.program_ndebug) << n.simbody.library;
  EXPECT_EQ(n.simbody.origin.rfind("Release build by scripts/setup.sh", 0) == 0, n.simbody.program_ndebug)
      << n.simbody.library;
}

// If this fails, summary.json's numeric_environment.simbody.origin misnames where the loaded Simbody
// came from: an installed copy under /usr/local passing for Debian's package, say.
TEST(Provenance, SimbodyOriginNamesCacheInstalledCopyDebianAndOther) {
  EXPECT_EQ(simbody_origin("/home/ann/.cache/hummingbird/simbody-3.7+dfsg-3-gcc-12.2.0/lib/libSimTKsimbody.so.3.7"),
            "Release build by scripts/setup.sh");
  EXPECT_EQ(simbody_origin("/usr/local/lib/hummingbird/libSimTKsimbody.so.3.7"),
            "Release build by scripts/setup.sh, installed");
  EXPECT_EQ(simbody_origin("/opt/hb/lib/hummingbird/libSimTKsimbody.so.3.7"),
            "Release build by scripts/setup.sh, installed");
  EXPECT_EQ(simbody_origin("/usr/lib/x86_64-linux-gnu/libSimTKsimbody.so.3.7"), "Debian package");
  EXPECT_EQ(simbody_origin("/opt/simbody/lib/libSimTKsimbody.so.3.7"), "other");
  EXPECT_EQ(simbody_origin(""), "other");
}

Provenance sample() {
  static const std::string sweep_text = "name: s\n", scene_text = "name: base\n";
  return collect_provenance(
      {{"lqr_hover", HB_BUILD_DIR "/plugins/lqr_hover.so"}},
      {{"sweep file", "s.yaml", &sweep_text}, {"base scene", "base.yaml", &scene_text}});
}

// The recorded form reads back to the same provenance (resume compares a file against a process).
TEST(Provenance, JsonRoundTripIsEqual) {
  const Provenance p = sample();
  EXPECT_EQ(p.plugins.at(0).sha256, sha256_file(HB_BUILD_DIR "/plugins/lqr_hover.so"));
  EXPECT_EQ(p.inputs.at(1).sha256, sha256_hex("name: base\n"));
  const Provenance back = provenance_from_json(nlohmann::json::parse(to_json(p).dump()));
  const ProvenanceDiff d = compare_provenance(p, back, "then", "now");
  EXPECT_TRUE(d.refused.empty() && d.warnings.empty());
  EXPECT_EQ(to_json(back), to_json(p));
}

// Each kind of difference is refused by name with both values; numerics only warn.
TEST(Provenance, EveryDifferenceIsNamed) {
  const Provenance a = sample();
  const auto refused = [&](Provenance b) { return compare_provenance(a, b, "then", "now").refused; };
  Provenance b = a;
  b.inputs[0].sha256 = sha256_hex("name: s2\n");
  ASSERT_EQ(refused(b).size(), 1u);
  EXPECT_EQ(refused(b)[0], "the sweep file differs: s.yaml then (sha256 " + a.inputs[0].sha256.substr(0, 12) +
                               "), s.yaml now (sha256 " + b.inputs[0].sha256.substr(0, 12) + ")");
  b = a;
  b.inputs[1].sha256 = "";  // Unreadable now: never taken as equal.
  ASSERT_EQ(refused(b).size(), 1u);
  EXPECT_NE(refused(b)[0].find("the base scene differs"), std::string::npos);
  EXPECT_NE(refused(b)[0].find("unreadable"), std::string::npos);
  b = a;
  b.plugins[0].path = "/elsewhere/lqr_hover.so";
  EXPECT_TRUE(refused(b).empty()) << "the same bytes at another path are the same plugin";
  b.plugins[0].sha256[0] = b.plugins[0].sha256[0] == '0' ? '1' : '0';
  ASSERT_EQ(refused(b).size(), 1u);
  EXPECT_NE(refused(b)[0].find("the plugin of controller 'lqr_hover' differs: " HB_BUILD_DIR
                               "/plugins/lqr_hover.so then"),
            std::string::npos)
      << refused(b)[0];
  b = a;
  b.plugins.push_back(a.plugins[0]);
  ASSERT_EQ(refused(b).size(), 1u);
  EXPECT_EQ(refused(b)[0], "the number of plugin files differs: 1 then, 2 now");
  b = a;
  b.version += "-other";
  ASSERT_EQ(refused(b).size(), 1u);
  EXPECT_EQ(refused(b)[0], "the program version: " + a.version + " then, " + b.version + " now");

  b = a;
  b.numerics.blas = "/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3";
  b.numerics.simbody.build = "other";
  const ProvenanceDiff d = compare_provenance(a, b, "then", "now");
  EXPECT_TRUE(d.refused.empty());
  ASSERT_EQ(d.warnings.size(), 2u);
  EXPECT_EQ(d.warnings[0], "BLAS " + a.numerics.blas + " then, " + b.numerics.blas + " now");
  EXPECT_NE(d.warnings[1].find("Simbody"), std::string::npos);
}

// A record without provenance (an older sweep.json) does not pass for this program's.
TEST(Provenance, AnEmptyRecordDiffers) {
  const ProvenanceDiff d =
      compare_provenance(provenance_from_json(nlohmann::json()), sample(), "then", "now");
  EXPECT_FALSE(d.refused.empty());
}

}  // namespace
}  // namespace hummingbird
