// The .vtu inputs the fuzzers (fuzz/vtu_fuzzer.cpp, docs/reliability.md) found to crash VTK 9.1's
// reader or keep it busy, reduced to what they show. The raw inputs also stay in the seed corpus
// (fuzz/corpus/vtu/crash-*), which CI replays on every run. The other readers' finds are in
// fuzz_regression_test.cpp.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "engine/errors.hpp"
#include "io/vtu_probe.hpp"
#include "io/vtu_reader.hpp"
#include "io/vtu_screen.hpp"
#include "render/load_scene.hpp"
#include "tests/support/file_bytes.hpp"
#include "tests/support/scratch_dir.hpp"

namespace densa {
namespace {

namespace fs = std::filesystem;
using testing_support::slurp;

// --- .vtu (fuzz/vtu_fuzzer.cpp) ----------------------------------------------------------------
// All these crashes are in VTK 9.1's vtkXMLUnstructuredGridReader, which trusts the file;
// io::read_vtu (used by `densa render` and `densa analyze`) runs io::screen_vtu first, then
// parses the file in a forked probe process (for the crashes the screen cannot see).

fs::path corpus(const char* name) { return fs::path(DENSA_SOURCE_DIR) / "fuzz/corpus/vtu" / name; }

// The screen refuses the corpus file `name` with an InputError whose message holds `reason`.
void expect_screen_refuses(const char* name, const std::string& reason) {
  try {
    io::screen_vtu(slurp(corpus(name)), "crash.vtu");
    ADD_FAILURE() << "accepted " << name;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
  }
}

// vtu crash-32437dd9: a FieldData DataArray of type "Float28": vtkXMLReader::
// ReadXMLInformation dereferences the null array it could not create (SIGSEGV, also without
// sanitizers).
TEST(FuzzRegression, VtuWithAnUnknownArrayTypeIsRefusedBeforeVtkSeesIt) {
  expect_screen_refuses("crash-32437dd9-unknown-array-type.vtu", "unknown array type \"Float28\"");
}

// vtu crash-ca5acf77: the same null dereference for a DataArray without a type attribute.
TEST(FuzzRegression, VtuArrayWithoutATypeIsRefusedBeforeVtkSeesIt) {
  expect_screen_refuses("crash-ca5acf77-array-without-type.vtu", "an array has no type");
}

// vtu crash-1c4e7857: a FieldData child misspelt <DataArr ...>: VTK takes it as an untyped
// array, the same null dereference.
TEST(FuzzRegression, VtuWithAnUnknownElementIsRefusedBeforeVtkSeesIt) {
  expect_screen_refuses("crash-1c4e7857-unknown-element.vtu", "unexpected element <DataArr>");
}

// vtu crash-d91e3bf1: an appended zlib header declaring a 270 GB compressed block: VTK
// allocates it before reading (std::bad_alloc; an out-of-memory abort under ASan).
TEST(FuzzRegression, VtuDeclaringAHugeBlockIsRefusedBeforeVtkSeesIt) {
  EXPECT_THROW(io::screen_vtu(slurp(corpus("crash-d91e3bf1-huge-block-size.vtu")), "crash.vtu"),
               InputError);
}

// vtu crash-efd2e0e7: no header_type attribute, so VTK reads UInt32 headers from UInt64 data
// and sees a block size of 0: integer division by zero in vtkXMLDataParser::
// ReadCompressedData (SIGFPE, also without sanitizers).
TEST(FuzzRegression, VtuDeclaringZeroByteBlocksIsRefusedBeforeVtkSeesIt) {
  expect_screen_refuses("crash-efd2e0e7-zero-block-size.vtu", "blocks of 0 bytes");
}

// vtu crash-4f5567cd (a CI fuzz run): the Strain array's zlib header says 0
// blocks but a last block of 8 bytes; VTK reads the missing block table (SIGSEGV in
// vtkXMLDataParser::ReadBlock). An empty array's header is [0, block size, 0], still accepted.
TEST(FuzzRegression, VtuDeclaringDataButNoBlocksIsRefusedBeforeVtkSeesIt) {
  expect_screen_refuses("crash-4f5567cd-data-but-no-blocks.vtu", "data but no blocks");
}

// vtu crash-11de5280 (a local fuzz run of the fix above): CellData with two
// arrays named "force_magnhtude": VTK creates one and dereferences a null pointer for the other
// in vtkXMLUnstructuredGridReader::ReadArrayForCells (SIGSEGV).
TEST(FuzzRegression, VtuWithTwoArraysOfOneNameIsRefusedBeforeVtkSeesIt) {
  expect_screen_refuses("crash-11de5280-duplicate-array-name.vtu",
                        "two arrays named \"force_magnhtude\"");
}

// vtu crash-1b8f3dba (a local fuzz run): VTK's
// vtkXMLDataParser::ReadCompressionHeader threw std::length_error from inside the parser and
// the process aborted (std::terminate). Its cause was the stray bytes before the appended
// data's '_' ("   DataArray_"), which the screen refuses (crash-fb23b9b2, below). The probe
// of io::read_vtu still catches what passes the screen: crash-b64hdr01 declares 2^61 blocks
// in the header of an inline base64 array, which the screen does not decode.
TEST(FuzzRegression, VtuThatCrashesVtkPastTheScreenIsRefusedByTheProbe) {
  expect_screen_refuses("crash-1b8f3dba-compression-header-length-error.vtu",
                        "the appended data does not start with '_'");
  const testing_support::ScratchDir scratch("densa_vtu_probe_");
  const fs::path f = scratch.path / "contacts_000000.vtu";
  fs::copy_file(corpus("crash-b64hdr01-inline-block-count-2e61.vtu"), f,
                fs::copy_options::overwrite_existing);
  EXPECT_NO_THROW(io::screen_vtu(slurp(f), f.string()));  // the screen does not see it
  try {
    io::read_vtu(f);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("VTK's reader crashes on it"), std::string::npos)
        << e.what();
  }
  // A good file still reads (the probe lets it through).
  fs::copy_file(corpus("contacts_zlib.vtu"), f, fs::copy_options::overwrite_existing);
  EXPECT_NO_THROW(io::read_vtu(f));
}

// vtu crash-fb23b9b2 (a CI fuzz run, a timeout): "<AppendedData
// encoding="raw">\n 0 _": VTK takes the byte after the white space, the '0', for the '_' and
// reads every array from two bytes before where the screen looked. Its headers were then
// garbage, past the screen, and the parse took more than 10 s.
TEST(FuzzRegression, VtuWithAStrayByteBeforeTheAppendedDataIsRefused) {
  expect_screen_refuses("crash-fb23b9b2-stray-byte-before-appended-data.vtu",
                        "the appended data does not start with '_'");
}

// vtu crash-04c3cd80 (a CI fuzz run, a timeout; found again locally in a minute): the zlib
// header of one array declares a last block of 671 088 648 bytes from 16 compressed bytes. VTK
// allocates and clears the declared size before inflating (15 s under ASan, in the probe and
// again in the parse). Deflate inflates a byte to at most 1032.
TEST(FuzzRegression, VtuBlockInflatingPastWhatZlibCanIsRefused) {
  expect_screen_refuses("crash-04c3cd80-block-inflating-past-zlib.vtu",
                        "a block of 671088648 bytes from 16 compressed bytes, more than "
                        "vtkZLibDataCompressor can inflate to");
}

// The first array's zlib header ([blocks, block size, last block size, compressed sizes], UInt64
// words right after the '_') edited to say its one block holds almost the whole appended data:
// each size alone fits in the file, the block and its header together do not.
TEST(FuzzRegression, VtuCompressedBlocksRunningPastTheFileAreRefused) {
  std::string text = slurp(corpus("contacts_zlib.vtu"));
  ASSERT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
  const std::size_t data = text.find('_', text.find("<AppendedData")) + 1;
  const std::uint64_t bytes = text.size() - data;
  std::uint64_t blocks = 0;
  std::memcpy(&blocks, text.data() + data, 8);
  ASSERT_EQ(blocks, 1u);
  EXPECT_NO_THROW(io::screen_vtu(text, "good.vtu"));
  const std::uint64_t too_long = bytes - 8;
  std::memcpy(text.data() + data + 24, &too_long, 8);
  try {
    io::screen_vtu(text, "edited.vtu");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("compressed blocks run past the end of the file"),
              std::string::npos)
        << e.what();
  }
}

// The probe tells a good file, one VTK crashes on and one it takes too long on apart, whatever
// the machine's speed: the good file and the crashing one have a minute, and the slow "file" is a
// named pipe that no one writes, whose open() blocks VTK's reader for ever (the child is killed
// at the limit and reaped). The limit the probe gives a file by its size is a formula.
TEST(FuzzRegression, VtuProbeSortsGoodCrashingAndSlowParses) {
  const fs::path good = corpus("contacts_zlib.vtu");
  EXPECT_EQ(io::probe_vtu(good, std::chrono::seconds(60)), io::VtuProbe::parses);
  EXPECT_EQ(
      io::probe_vtu(corpus("crash-b64hdr01-inline-block-count-2e61.vtu"), std::chrono::seconds(60)),
      io::VtuProbe::crashes);
  const testing_support::ScratchDir scratch("densa_vtu_probe_fifo_");
  const fs::path fifo = scratch.path / "never_written.vtu";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(io::probe_vtu(fifo, std::chrono::milliseconds(100)), io::VtuProbe::too_slow);
  EXPECT_EQ(io::vtu_probe_limit(0), std::chrono::milliseconds(1000));
  EXPECT_EQ(io::vtu_probe_limit(150'000'000), std::chrono::milliseconds(151'000));
}

// The probe's child dies of its crash by the signal's default action: a handler of the host
// process (a sanitizer's, libFuzzer's) does not run in it. Here the test's own handlers would
// leave a file behind if they ran in the child. crash-f07619c2 (a local fuzz run) passes the
// screen and makes VTK 9.1 dereference a null pointer (SIGSEGV): a VTKFile of type
// "UnstrucPieceGrid" with an inline base64 array and no header_type.
fs::path g_marker;  // where the handler writes (set before it is installed)
extern "C" void mark_and_exit(int) {
  const int fd = ::open(g_marker.c_str(), O_WRONLY | O_CREAT, 0644);
  if (fd >= 0) ::close(fd);
  ::_exit(1);
}
TEST(FuzzRegression, VtuProbeChildDiesWithoutTheHostsCrashHandlers) {
  const testing_support::ScratchDir scratch("densa_vtu_probe_signals_");
  g_marker = scratch.path / "handler_ran";
  struct sigaction mark;
  struct sigaction old_segv;
  struct sigaction old_abrt;
  std::memset(&mark, 0, sizeof mark);
  mark.sa_handler = mark_and_exit;
  sigemptyset(&mark.sa_mask);
  ASSERT_EQ(sigaction(SIGSEGV, &mark, &old_segv), 0);
  ASSERT_EQ(sigaction(SIGABRT, &mark, &old_abrt), 0);
  const io::VtuProbe result = io::probe_vtu(
      corpus("crash-f07619c2-null-dereference-past-the-screen.vtu"), std::chrono::seconds(60));
  sigaction(SIGSEGV, &old_segv, nullptr);
  sigaction(SIGABRT, &old_abrt, nullptr);
  EXPECT_EQ(result, io::VtuProbe::crashes);
  EXPECT_FALSE(fs::exists(g_marker)) << "a crash handler of the host ran in the probe's child";
}

TEST(FuzzRegression, VtuScreenAcceptsWhatDensaWrites) {
  for (const char* f : {"contacts_zlib.vtu", "particles_zlib.vtu", "box_zlib.vtu",
                        "contacts_ascii.vtu", "contacts_empty_zlib.vtu"})
    EXPECT_NO_THROW(io::screen_vtu(slurp(corpus(f)), f)) << f;
}

// The whole path of `densa render`: load_scene -> io::read_vtu, which screens first.
TEST(FuzzRegression, RenderRefusesTheVtuCrashInputs) {
  const testing_support::ScratchDir scratch("densa_vtu_regression_");
  const fs::path& dir = scratch.path;
  for (const char* f :
       {"crash-32437dd9-unknown-array-type.vtu", "crash-d91e3bf1-huge-block-size.vtu",
        "crash-efd2e0e7-zero-block-size.vtu", "crash-ca5acf77-array-without-type.vtu",
        "crash-1c4e7857-unknown-element.vtu", "crash-4f5567cd-data-but-no-blocks.vtu",
        "crash-11de5280-duplicate-array-name.vtu",
        "crash-1b8f3dba-compression-header-length-error.vtu",
        "crash-04c3cd80-block-inflating-past-zlib.vtu"}) {
    fs::copy_file(corpus(f), dir / "contacts_000000.vtu", fs::copy_options::overwrite_existing);
    EXPECT_THROW(render::load_scene(dir / "contacts_000000.vtu"), InputError) << f;
  }
}

// vtu_fuzzer: a contacts file that VTK reads, whose line cell names a point the file does not
// have. load_scene_file skips such a segment; reading the point is a SIGSEGV in VTK's GetTuple.
TEST(FuzzRegression, VtuCellNamingAMissingPointIsSkippedNotRead) {
  const testing_support::ScratchDir scratch("densa_vtu_points_");
  const fs::path f = scratch.path / "contacts_000000.vtu";
  fs::copy_file(corpus("crash-df2c21fc-cell-point-out-of-range.vtu"), f,
                fs::copy_options::overwrite_existing);
  try {
    const auto scene = render::load_scene_file(f, false);
    for (const auto& s : scene.segments) {
      EXPECT_TRUE(std::isfinite(s.from[0]) && std::isfinite(s.to[0]));
    }
  } catch (const InputError&) {
    // refusing the file is as good as skipping the segment
  }
}

}  // namespace
}  // namespace densa
