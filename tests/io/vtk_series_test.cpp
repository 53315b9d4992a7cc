// The .vtu series (io/vtk_writer.hpp VtkSeriesWriter) and their .pvd collections: strain as the
// timestep, resume truncation and numbering, and the collection parser's ParaView variants and
// malformed files.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>

#include "engine/errors.hpp"
#include "io/pvd_collection.hpp"
#include "io/vtk_writer.hpp"
#include "tests/support/vtk_test_support.hpp"

namespace fs = std::filesystem;
using densa::io::PvdEntry;
using namespace densa::vtk_test;

TEST(VtkSeries, SeriesWritesCollectionsWithStrainTimesteps) {
  ScratchDir dir;
  densa::io::VtkSeriesWriter writer(dir.path / "run", false);
  const std::vector<double> strains = {0.0, 0.1, 0.2, 1.0 / 3.0};
  for (double s : strains) writer.write(frame_at(s));
  EXPECT_EQ(writer.frames_written(), 4);
  EXPECT_FALSE(has_tmp_files(dir.path / "run"));
  for (const std::string kind : {"particles", "contacts", "box"}) {
    SCOPED_TRACE(kind);
    const fs::path pvd = dir.path / "run" / (kind + ".pvd");
    const std::string text = read_text(pvd);
    EXPECT_EQ(text.rfind("<?xml version=\"1.0\"?>", 0), 0u);
    EXPECT_NE(
        text.find("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">"),
        std::string::npos);
    EXPECT_NE(text.find("<DataSet timestep=\"0.1\" group=\"\" part=\"0\" file=\"" + kind +
                        "_000001.vtu\"/>"),
              std::string::npos);
    const std::vector<PvdEntry> entries = densa::io::parse_pvd(text, pvd.string());
    ASSERT_EQ(entries.size(), strains.size());
    for (std::size_t k = 0; k < strains.size(); ++k) {
      EXPECT_NEAR(entries[k].timestep, strains[k], 1e-11);
      EXPECT_EQ(entries[k].file, densa::io::VtkSeriesWriter::file_name(kind, static_cast<int>(k)));
      auto grid = read_vtu(dir.path / "run" / entries[k].file);
      EXPECT_EQ(grid->GetFieldData()->GetArray("TimeValue")->GetComponent(0, 0), strains[k]);
    }
  }
  EXPECT_EQ(densa::io::VtkSeriesWriter::file_name("particles", 3), "particles_000003.vtu");
}

TEST(VtkSeries, ResumeDropsLaterEntriesAndContinuesNumbering) {
  ScratchDir dir;
  {
    densa::io::VtkSeriesWriter first(dir.path, false);
    for (double s : {0.0, 0.1, 0.2, 0.3, 0.4}) first.write(frame_at(s));
  }
  densa::io::VtkSeriesWriter resumed(dir.path, false);
  resumed.open_for_resume(0.2);  // checkpoint at strain 0.2: frames 3 and 4 are stale
  EXPECT_EQ(resumed.frames_written(), 3);
  EXPECT_FALSE(fs::exists(dir.path / "particles_000003.vtu"));
  EXPECT_FALSE(fs::exists(dir.path / "contacts_000004.vtu"));
  EXPECT_TRUE(fs::exists(dir.path / "box_000002.vtu"));
  // Truncated on disk already, before any new frame.
  EXPECT_EQ(densa::io::PvdCollection::load(dir.path / "particles.pvd").entries().size(), 3u);

  resumed.write(frame_at(0.25));
  resumed.write(frame_at(0.3));
  EXPECT_EQ(resumed.frames_written(), 5);
  for (const std::string kind : {"particles", "contacts", "box"}) {
    SCOPED_TRACE(kind);
    const auto collection = densa::io::PvdCollection::load(dir.path / (kind + ".pvd"));
    const std::vector<double> expected = {0.0, 0.1, 0.2, 0.25, 0.3};
    ASSERT_EQ(collection.entries().size(), expected.size());
    for (std::size_t k = 0; k < expected.size(); ++k) {
      EXPECT_NEAR(collection.entries()[k].timestep, expected[k], 1e-12);
      EXPECT_EQ(collection.entries()[k].file,
                densa::io::VtkSeriesWriter::file_name(kind, static_cast<int>(k)));
    }
  }
  auto grid = read_vtu(dir.path / "particles_000003.vtu");
  EXPECT_EQ(grid->GetFieldData()->GetArray("TimeValue")->GetComponent(0, 0), 0.25);
}

TEST(VtkSeries, ResumeKeepsTheFrameAtTheCheckpointStrain) {
  ScratchDir dir;
  {
    densa::io::VtkSeriesWriter first(dir.path, false);
    // Accumulated like a run loop does: not exactly 0.3 in binary.
    double strain = 0.0;
    for (int k = 0; k < 3; ++k) strain += 0.1;
    first.write(frame_at(0.1));
    first.write(frame_at(strain));
    first.write(frame_at(strain + 0.1));
    densa::io::VtkSeriesWriter resumed(dir.path, false);
    resumed.open_for_resume(strain);
    EXPECT_EQ(resumed.frames_written(), 2);
  }
}

TEST(VtkSeries, ResumeWithoutCollectionsStartsAtZero) {
  ScratchDir dir;
  densa::io::VtkSeriesWriter writer(dir.path / "fresh", true);
  writer.open_for_resume(5.0);
  EXPECT_EQ(writer.frames_written(), 0);
  writer.write(frame_at(5.1));
  EXPECT_TRUE(fs::exists(dir.path / "fresh" / "contacts_000000.vtu"));
  auto contacts = read_vtu(dir.path / "fresh" / "contacts_000000.vtu");
  EXPECT_EQ(contacts->GetNumberOfCells(), 6);  // lubrication pairs included
}

TEST(VtkSeries, PvdParserAcceptsParaViewVariants) {
  const std::string text =
      "<?xml version=\"1.0\"?>\n<!-- <DataSet timestep=\"9\" file=\"commented.vtu\"/> -->\n"
      "<VTKFile type='Collection' version='0.1'>\n <Collection>\n"
      "  <DataSet part=\"0\" file=\"a&amp;b_000000.vtu\" timestep=\"0\"/>\n"
      "  <DataSet\n   timestep = '1.5e-1'\n   group=''\n   file='x/b_000001.vtu' >\n"
      "  </DataSet>\n"
      "</Collection></VTKFile>\n";
  const auto entries = densa::io::parse_pvd(text, "t.pvd");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].timestep, 0.0);
  EXPECT_EQ(entries[0].file, "a&b_000000.vtu");
  EXPECT_EQ(entries[1].timestep, 0.15);
  EXPECT_EQ(entries[1].file, "x/b_000001.vtu");
  // And our own output parses back to the same entries.
  const auto again = densa::io::parse_pvd(densa::io::format_pvd(entries), "again.pvd");
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(again[0].file, entries[0].file);
  EXPECT_EQ(again[1].timestep, entries[1].timestep);
}

TEST(VtkSeries, PvdParserRejectsMalformedFiles) {
  EXPECT_THROW(densa::io::parse_pvd("<VTKFile></VTKFile>", "x.pvd"), densa::InputError);
  EXPECT_THROW(densa::io::parse_pvd("<Collection><DataSet file=\"a.vtu\"/>", "x.pvd"),
               densa::InputError);
  EXPECT_THROW(
      densa::io::parse_pvd("<Collection><DataSet timestep=\"abc\" file=\"a.vtu\"/>", "x.pvd"),
      densa::InputError);
  EXPECT_THROW(densa::io::parse_pvd("<Collection><DataSet timestep=\"1\" file=\"a.vtu", "x.pvd"),
               densa::InputError);
  try {
    densa::io::parse_pvd("<Collection>\n\n<DataSet timestep=\"1\"/>", "run/particles.pvd");
    FAIL();
  } catch (const densa::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run/particles.pvd:3"), std::string::npos) << e.what();
  }
}

TEST(VtkSeries, ResumeOnMalformedCollectionIsAnInputError) {
  ScratchDir dir;
  std::ofstream(dir.path / "particles.pvd") << "garbage";
  densa::io::VtkSeriesWriter writer(dir.path, false);
  EXPECT_THROW(writer.open_for_resume(1.0), densa::InputError);
}
