// Hostile inputs (issue 14): small files on disk that claim huge work. Each
// case runs the topomatch binary under an address-space limit (ulimit -v),
// so a regression fails with "out of memory" instead of eating the machine,
// and checks the exit code and the one-line message naming the limit.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "cli/cli_run.h"
#include "common/sanitizers.h"
#include "mesh/generate.h"
#include "mesh/io.h"
#include "testing/testing.h"

namespace fs = std::filesystem;

namespace topomatch {
namespace {

using Result = testing::CliResult;
using testing::q;
using testing::read_file;

// Address space for one run: 1.5 GB, far below what the defects took
// (3.1 GB, 6.4 GB) and above what any case needs when handled. Sanitizer
// builds reserve terabytes of shadow memory, so they run without the limit.
#if TOPOMATCH_ASAN
constexpr const char* kLimit = "";
#else
constexpr const char* kLimit = "ulimit -v 1500000; ";
#endif

Result run(const std::string& args, const fs::path& dir) {
  // Run in `dir`, so that a relative output such as a file named "-" would land there.
  return testing::run_shell("cd " + q(dir) + " && bash -c \"" + kLimit + "exec '" + TOPOMATCH_EXE + "' " + args + "\"",
                            dir);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// One gzip member of `bytes`.
std::string gzip_member(const std::string& bytes) {
  z_stream zs{};
  EXPECT_EQ(deflateInit2(&zs, 1, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&zs, bytes.size()) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  zs.avail_in = static_cast<uInt>(bytes.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&zs, Z_FINISH), Z_STREAM_END);
  out.resize(out.size() - zs.avail_out);
  deflateEnd(&zs);
  return out;
}

// `head` followed by `times` x 64 MiB of `fill`, as concatenated gzip members
// (which the reader accepts, like gzip -c a b): about 64 KiB per 64 MiB.
void write_bomb(const fs::path& path, const std::string& head, char fill, int times) {
  const std::string chunk = gzip_member(std::string(std::size_t{64} << 20, fill));
  std::ofstream out(path, std::ios::binary);
  if (!head.empty()) out << gzip_member(head);
  for (int i = 0; i < times; ++i) out << chunk;
}

const std::string kTetOff = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

TEST(Hostile, GzipOfZerosIsRejectedFromItsFirstBytes) {
  const fs::path dir = testing::scratch_dir();
  write_bomb(dir / "x.off.gz", "", '\0', 16);  // 1 GiB of zeros, 1 MB on disk
  const Result r = run("info " + q(dir / "x.off.gz"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "x.off.gz: binary data, not an OFF file")) << r.err;
}

TEST(Hostile, GzipOverTheSizeLimitStopsAtTheLimit) {
  const fs::path dir = testing::scratch_dir();
  write_bomb(dir / "x.off.gz", kTetOff, ' ', 16);  // a valid OFF, then 1 GiB of spaces
  Result r = run("--max-input-size 256M info " + q(dir / "x.off.gz"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "decompresses to more than 256 MiB (--max-input-size)")) << r.err;
  // The limit can be raised and also lowered; the environment sets it too.
  r = run("info " + q(dir / "x.off.gz"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "decompresses to more than 512 MiB (--max-input-size)")) << r.err;
}

TEST(Hostile, PlainFileOverTheSizeLimitIsNotRead) {
  const fs::path dir = testing::scratch_dir();
  std::ofstream(dir / "big.off") << kTetOff << std::string(4096, ' ');
  const Result r = run("--max-input-size 1K info " + q(dir / "big.off"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "is larger than the limit of 1 KiB (--max-input-size)")) << r.err;
}

std::string matrix_header(std::size_t names) {
  std::string line;
  for (std::size_t i = 0; i < names; ++i) line += "\tm" + std::to_string(i);
  return line + "\n";
}

TEST(Hostile, MatrixHeaderAloneAllocatesNothingBig) {
  const fs::path dir = testing::scratch_dir();
  std::ofstream(dir / "c.cla") << "PSB 1\n1 2\n\nc 0 2\nm0\nm1\n";
  std::ofstream(dir / "big.tsv") << matrix_header(200'000);
  std::ofstream(dir / "rowless.tsv") << matrix_header(15'000);
  Result r = run("eval --classes " + q(dir / "c.cla") + " --matrix " + q(dir / "big.tsv"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "200000 models, over the limit of 20000 (--max-matrix)")) << r.err;
  r = run("eval --classes " + q(dir / "c.cla") + " --matrix " + q(dir / "rowless.tsv"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "0 rows for 15000 names")) << r.err;
}

TEST(Hostile, HugeBinaryStlIsRejectedFromItsHeader) {
  const fs::path dir = testing::scratch_dir();
  std::string header(80, ' ');
  const std::uint32_t count = 5'000'000;  // 250 MB of triangles: 15 M vertices
  for (int k = 0; k < 4; ++k) header.push_back(static_cast<char>((count >> (8 * k)) & 0xff));
  write_bomb(dir / "soup.stl.gz", header, '\x01', 4);  // 256 MiB after the header
  const Result r = run("info " + q(dir / "soup.stl.gz"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "15000000 vertices, over the limit of 10000000 (--max-vertices)")) << r.err;
}

TEST(Hostile, HugePolygonIsRejected) {
  const fs::path dir = testing::scratch_dir();
  const int n = 50'000;
  std::ostringstream off;
  off << "OFF\n" << n << " 1 0\n";
  for (int i = 0; i < n; ++i) off << std::cos(2 * M_PI * i / n) << ' ' << std::sin(2 * M_PI * i / n) << " 0\n";
  off << n;
  for (int i = 0; i < n; ++i) off << ' ' << i;
  off << '\n';
  std::ofstream(dir / "disc.off") << off.str();
  Result r = run("info " + q(dir / "disc.off"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "face 0 has 50000 corners, over the limit of 1000 (--max-polygon)")) << r.err;
  // Limits are global options, also after the subcommand, and environment variables.
  std::ofstream(dir / "tet.off") << kTetOff;
  r = run("info " + q(dir / "tet.off") + " --max-polygon 2", dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "face 0 has 3 corners, over the limit of 2 (--max-polygon)")) << r.err;
  r = run("info " + q(dir / "tet.off"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  ::setenv("TOPOMATCH_MAX_POLYGON", "2", 1);
  r = run("info " + q(dir / "tet.off"), dir);
  ::unsetenv("TOPOMATCH_MAX_POLYGON");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "over the limit of 2 (--max-polygon)")) << r.err;
}

TEST(Hostile, BuildOverTheMemoryBudgetFailsClearly) {
  const fs::path dir = testing::scratch_dir();
  save_mesh(dir / "sphere.off", make_icosphere(4));
  Result r = run("--max-build-memory 1M info " + q(dir / "sphere.off"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "over the budget of 1 MiB (--max-build-memory)")) << r.err;
  r = run("info " + q(dir / "sphere.off"), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  r = run("--max-build-memory lots info " + q(dir / "sphere.off"), dir);
  EXPECT_EQ(r.code, 2) << r.err;
}

// ---------------------------------------------------------------- output files

TEST(Hostile, OutputRefusesDevicesFifosAndDirectories) {
  const fs::path dir = testing::scratch_dir();
  std::ofstream(dir / "tet.off") << kTetOff;
  ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
  fs::create_directories(dir / "folder");
  // Devices only when not root: as root, a regression would replace /dev/full
  // itself (it did); the FIFO below takes the same path through the code.
  for (const char* target : {"/dev/full", "/dev/null"}) {
    if (::geteuid() == 0) break;
    const Result r = run("mrg " + q(dir / "tet.off") + " -o " + target, dir);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_TRUE(has(r.err, std::string(target) + ": is a character device; refusing to replace it")) << r.err;
    struct stat st {};
    ASSERT_EQ(::stat(target, &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << target;
  }
  Result r = run("mrg " + q(dir / "tet.off") + " -o " + q(dir / "fifo"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "fifo: is a FIFO; refusing to replace it")) << r.err;
  EXPECT_TRUE(fs::is_fifo(dir / "fifo"));
  r = run("mrg " + q(dir / "tet.off") + " -o " + q(dir / "folder"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "folder: is a directory; refusing to replace it")) << r.err;
  EXPECT_FALSE(has(r.err, "Success")) << r.err;
  r = run("mrg " + q(dir / "tet.off") + " -o " + q(dir / "no" / "such" / "x.tmrg"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "No such file or directory")) << r.err;
}

TEST(Hostile, OutputFollowsSymlinksAndLeavesOtherFilesAlone) {
  const fs::path dir = testing::scratch_dir();
  std::ofstream(dir / "tet.off") << kTetOff;
  std::ofstream(dir / "real.tmrg") << "old";
  fs::permissions(dir / "real.tmrg", fs::perms(0640));
  fs::create_symlink(dir / "real.tmrg", dir / "link.tmrg");
  std::ofstream(dir / "link.tmrg.tmp") << "mine";
  std::ofstream(dir / "real.tmrg.tmp") << "mine too";
  Result r = run("mrg " + q(dir / "tet.off") + " -o " + q(dir / "link.tmrg"), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir / "link.tmrg"));
  EXPECT_EQ(read_file(dir / "real.tmrg").substr(0, 4), "TMRG");
  EXPECT_EQ(fs::status(dir / "real.tmrg").permissions() & fs::perms::all, fs::perms(0640));
  EXPECT_EQ(read_file(dir / "link.tmrg.tmp"), "mine");
  EXPECT_EQ(read_file(dir / "real.tmrg.tmp"), "mine too");
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 7u);  // tet.off, real, link, two .tmp, out.txt, err.txt: no temporary left
  fs::create_symlink(dir / "missing", dir / "dangling.tmrg");
  r = run("mrg " + q(dir / "tet.off") + " -o " + q(dir / "dangling.tmrg"), dir);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(has(r.err, "symbolic link to a missing file")) << r.err;
}

TEST(Hostile, DashWritesTextToStandardOutput) {
  const fs::path dir = testing::scratch_dir();
  std::ofstream(dir / "tet.off") << kTetOff;
  save_mesh(dir / "b.off", make_icosphere(1));
  std::ofstream(dir / "tet2.off") << kTetOff;
  Result r = run("compare " + q(dir / "tet.off") + " " + q(dir / "b.off") + " " + q(dir / "tet2.off") + " -o -", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, 8), "\ttet\tb\tt");
  r = run("mrg " + q(dir / "tet.off") + " -o -", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "\"format\": \"topomatch-mrg\"")) << r.out.substr(0, 200);
  EXPECT_FALSE(fs::exists(dir / "-"));
}

}  // namespace
}  // namespace topomatch
