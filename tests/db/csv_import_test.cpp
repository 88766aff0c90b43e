#include "rig/db/csv_import.h"

#include <gtest/gtest.h>

#include "temp_db.h"

namespace rig::db {
namespace {

using solver::Vec3;
using testing::TempDir;
using testing::test_data;

const std::string kHeader =
    "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z\n";
// sha256sum tests/data/paper-table1.csv
constexpr const char* kPaperTable1Sha256 =
    "4e081ff93cf533edf8b4db37c13470a863fa776de8c5dfe7828a7c596de63aad";

int64_t count_rows(Store& store, const char* table) {
  Statement query(store.database(), std::string("SELECT count(*) FROM ") + table);
  query.step();
  return query.get_int(0);
}

TEST(CsvImport, PaperTable1ImportsEightPairs) {
  TempDir dir;
  Store store(dir.db());
  const auto file = test_data("paper-table1.csv");
  const ImportResult imported =
      import_csv(store, file, {.sensor = "paper", .notes = "Table 1", .tool_version = "0.1.0"});
  EXPECT_EQ(imported.readings, 8);

  const SessionRecord session = store.session(imported.session_id);
  EXPECT_EQ(session.source, "import");
  EXPECT_EQ(session.source_file, file.string());
  EXPECT_EQ(session.source_sha256, kPaperTable1Sha256);
  EXPECT_EQ(session.sensor, "paper");
  EXPECT_EQ(session.notes, "Table 1");
  EXPECT_EQ(session.tool_version, "0.1.0");
  EXPECT_EQ(session.status, SessionStatus::kCompleted);
  EXPECT_EQ(session.readings, 8);
  EXPECT_EQ(store.steps(imported.session_id).size(), 16u);

  const auto pairs = store.reading_pairs(imported.session_id);
  ASSERT_EQ(pairs.size(), 8u);
  for (size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].label, "t" + std::to_string(i + 1));
    EXPECT_EQ(pairs[i].set, solver::ReadingSet::kFit);
    EXPECT_EQ(pairs[i].attitude.phi_deg, 45.0 * static_cast<double>(i));
  }
  EXPECT_EQ(pairs[0].attitude, (solver::Attitude{0, 0, 0}));
  EXPECT_EQ(pairs[0].reference_nT, Vec3(-17811, 24485, 35504));
  EXPECT_EQ(pairs[0].measured_nT, Vec3(-16214, 25628, 36443));
  EXPECT_DOUBLE_EQ(pairs[0].reference_total_nT, Vec3(-17811, 24485, 35504).norm());
  EXPECT_EQ(pairs[3].attitude, (solver::Attitude{135, 20, 8}));
  EXPECT_EQ(pairs[3].reference_nT, Vec3(25133, -16369, 35879));
  EXPECT_EQ(pairs[3].measured_nT, Vec3(25189, -13637, 38534));
  EXPECT_EQ(pairs[7].attitude, (solver::Attitude{315, 8, -20}));
  EXPECT_EQ(pairs[7].reference_nT, Vec3(-15612, -530, 43866));
  EXPECT_EQ(pairs[7].measured_nT, Vec3(-13992, 1413, 45620));
}

TEST(CsvImport, ParseAloneGivesPairsAndSha256) {
  const ParsedCsv parsed = parse_reading_csv(test_data("paper-table1.csv"));
  EXPECT_EQ(parsed.pairs.size(), 8u);
  EXPECT_EQ(parsed.sha256, kPaperTable1Sha256);
}

TEST(CsvImport, ScalarReferencesPairWithTotalOnly) {
  TempDir dir;
  Store store(dir.db());
  const auto file =
      dir.write("scalar.csv",
                "label,set,phi_deg,gamma_deg,theta_deg,ref_total,meas_x,meas_y,meas_z\n"
                "a,fit,0,0,0,50000,1,2,3\n"
                "b,test,90,0,0,50000.5,4,5,6\n");
  const ImportResult imported = import_csv(store, file, {.tool_version = "t"});
  EXPECT_EQ(imported.readings, 2);
  const auto pairs = store.reading_pairs(imported.session_id);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_FALSE(pairs[0].has_reference_vector());
  EXPECT_EQ(pairs[0].reference_total_nT, 50000.0);
  EXPECT_EQ(pairs[0].measured_nT, Vec3(1, 2, 3));
  EXPECT_EQ(pairs[1].set, solver::ReadingSet::kTest);
  EXPECT_EQ(pairs[1].reference_total_nT, 50000.5);
  const auto steps = store.steps(imported.session_id);
  ASSERT_EQ(steps.size(), 4u);
  EXPECT_EQ(steps[0].phase, "reference");
  EXPECT_EQ(steps[0].total_nT, 50000.0);
  EXPECT_FALSE(steps[0].mean_nT);
}

TEST(CsvImport, AcceptsBomCrlfWhitespaceCommentsAnyOrderAndCase) {
  TempDir dir;
  const auto file = dir.write("loose.csv",
                              "\xEF\xBB\xBF# exported by hand\r\n"
                              "\r\n"
                              " Meas_X , meas_y,meas_z, label ,SET,theta_deg,gamma_deg,phi_deg,"
                              "ref_z,ref_y,ref_x\r\n"
                              "  # a comment inside\r\n"
                              "4, 5 ,6, t1 ,fit,+3,2,1,-3e0,2.5,1\r\n"
                              "\r\n"
                              "7,8,9,t2,Test,0,0,0,1,1,1");  // no final newline
  const ParsedCsv parsed = parse_reading_csv(file);
  ASSERT_EQ(parsed.pairs.size(), 2u);
  EXPECT_EQ(parsed.pairs[0].label, "t1");
  EXPECT_EQ(parsed.pairs[0].attitude, (solver::Attitude{1, 2, 3}));
  EXPECT_EQ(parsed.pairs[0].reference_nT, Vec3(1, 2.5, -3));
  EXPECT_EQ(parsed.pairs[0].measured_nT, Vec3(4, 5, 6));
  EXPECT_EQ(parsed.pairs[1].set, solver::ReadingSet::kTest);
}

TEST(CsvImport, MessageIsFileLineColumnWhat) {
  TempDir dir;
  const auto file = dir.write("bad.csv", kHeader + "a,fit,0,x,0,1,2,3,4,5,6\n");
  try {
    parse_reading_csv(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ":2:4: gamma_deg: 'x' is not a number");
    EXPECT_EQ(e.file(), file.string());
  }
}

TEST(CsvImport, TheLeftmostOfTwoProblemsIsReported) {
  TempDir dir;
  // Column order differs from the order the values are used in.
  const auto file = dir.write("two.csv",
                              "meas_x,meas_y,meas_z,ref_x,ref_y,ref_z,phi_deg,gamma_deg,theta_deg,"
                              "set,label\n"
                              "1,2,bad,1,2,3,worse,0,0,nope,a\n");
  try {
    parse_reading_csv(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.column(), 3) << e.what();
  }
}

TEST(CsvImport, ParseThenImportReadingsLeavesNoDatabaseForABadFile) {
  TempDir dir;
  const auto bad = dir.write("bad.csv", kHeader);
  EXPECT_THROW(parse_reading_csv(bad), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.db()));  // the caller never got to open it

  const auto good = test_data("paper-table1.csv");
  const ParsedCsv parsed = parse_reading_csv(good);
  Store store(dir.db());
  const ImportResult imported = import_readings(store, good, parsed, {.tool_version = "t"});
  EXPECT_EQ(imported.readings, 8);
  EXPECT_EQ(store.session(imported.session_id).source_sha256, kPaperTable1Sha256);
}

// The import streams its file through a 1 MiB buffer, a block of 1024 readings at a time: a
// repeat blocks and buffers apart is still found, with both lines, and nothing is written.
TEST(CsvImport, ARepeatFarApartInALargeFileIsFoundAndNothingIsWritten) {
  TempDir dir;
  std::string text = "# many readings\n" + kHeader;
  for (int i = 0; i < 30000; ++i)
    text += "r" + std::to_string(i) + ",fit,0,0,0,1,2,3,4,5," + std::to_string(36000 + i) + "\n";
  text += "r17,test,0,0,0,1,2,3,4,5,6\n";
  const auto file = dir.write("large.csv", text);
  Store store(dir.db());
  try {
    import_csv(store, file, {.tool_version = "t"});
    FAIL() << "imported a repeated label";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 30003) << e.what();
    EXPECT_EQ(e.column(), 1) << e.what();
    EXPECT_NE(std::string(e.what()).find("duplicate label 'r17' (first on line 20)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(store.sessions().empty());
  EXPECT_EQ(count_rows(store, "reading_blocks"), 0);
}

TEST(CsvImport, AStreamedImportStoresWhatTheParserReads) {
  TempDir dir;
  std::string text = kHeader;
  for (int i = 0; i < 2500; ++i)
    text += "r" + std::to_string(i) + (i % 7 ? ",fit," : ",test,") + std::to_string(i % 360) +
            ",1.5,-2.25,1e4," + std::to_string(20000 + i) + ".125,-3e4,4,5,6\n";
  const auto file = dir.write("blocks.csv", text);
  const ParsedCsv parsed = parse_reading_csv(file);
  Store store(dir.db());
  const ImportResult imported = import_csv(store, file, {.tool_version = "t"});
  EXPECT_EQ(imported.readings, 2500);
  EXPECT_EQ(count_rows(store, "reading_blocks"), 3);  // 1024 + 1024 + 452
  EXPECT_EQ(store.session(imported.session_id).source_sha256, parsed.sha256);
  const auto pairs = store.reading_pairs(imported.session_id);
  ASSERT_EQ(pairs.size(), parsed.pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    EXPECT_EQ(pairs[i].label, parsed.pairs[i].label);
    EXPECT_EQ(pairs[i].set, parsed.pairs[i].set);
    EXPECT_EQ(pairs[i].attitude, parsed.pairs[i].attitude);
    EXPECT_EQ(pairs[i].reference_nT, parsed.pairs[i].reference_nT);
    EXPECT_EQ(pairs[i].measured_nT, parsed.pairs[i].measured_nT);
  }
}

TEST(CsvImport, MissingFileIsAnInputError) {
  TempDir dir;
  EXPECT_THROW(parse_reading_csv(dir.path() / "nope.csv"), InputError);
  EXPECT_THROW(parse_reading_csv(dir.path()), InputError);
}

TEST(CsvImport, FailureMidImportLeavesNothing) {
  TempDir dir;
  Store store(dir.db());
  // A write failure after the readings are stored (marking the session complete, the last
  // write): the whole import must roll back.
  store.database().execute(
      "CREATE TRIGGER fail_completion BEFORE UPDATE OF status ON sessions "
      "WHEN NEW.status = 'completed' BEGIN SELECT RAISE(ABORT, 'injected failure'); END");
  EXPECT_THROW(import_csv(store, test_data("paper-table1.csv"), {.tool_version = "t"}), Error);
  EXPECT_TRUE(store.sessions().empty());
  EXPECT_EQ(count_rows(store, "reading_blocks"), 0);
  EXPECT_EQ(count_rows(store, "steps"), 0);
}

struct BadCase {
  const char* name;
  std::string content;
  int line;
  int column;
  const char* message;  // a part of what()
};

TEST(CsvImport, ACompleteLastLineWithoutNewlineImports) {
  TempDir dir;
  const auto file = dir.write("ok.csv", kHeader +
                                            "a,fit,0,0,0,1,2,3,4,5,36443\n"
                                            "b,fit,0,0,0,1,2,3,4,5,-42141.5\n"
                                            "c,fit,0,0,0,1,2,3,4,5,38534");
  EXPECT_EQ(parse_reading_csv(file).pairs.size(), 3u);
}

TEST(CsvImport, ALastLineWithItsNewlineIsNeverTakenForCutOff) {
  TempDir dir;
  const auto file =
      dir.write("ok.csv", kHeader + "a,fit,0,0,0,1,2,3,4,5,36443\nb,fit,0,0,0,1,2,3,4,5,7\n");
  EXPECT_EQ(parse_reading_csv(file).pairs.size(), 2u);
}

TEST(CsvImport, TheRangeCanBeWidened) {
  TempDir dir;
  const auto file = dir.write("wide.csv", kHeader + "a,fit,7200,0,0,1,2,3,4e7,5,6\n");
  EXPECT_THROW(parse_reading_csv(file), InputError);
  const auto parsed = parse_reading_csv(file, {.max_field_nT = 1e8, .max_angle_deg = 7200});
  ASSERT_EQ(parsed.pairs.size(), 1u);
  EXPECT_EQ(parsed.pairs[0].measured_nT.x(), 4e7);
}

TEST(CsvImport, LabelsInUtf8Import) {
  TempDir dir;
  const auto file = dir.write(
      "utf8.csv", kHeader + "\xCE\xA9-\xE2\x82\xAC-\xF0\x9F\xA7\xAD,fit,0,0,0,1,2,3,4,5,6\n");
  EXPECT_EQ(parse_reading_csv(file).pairs.at(0).label, "\xCE\xA9-\xE2\x82\xAC-\xF0\x9F\xA7\xAD");
}

class CsvImportBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(CsvImportBad, IsRefusedWithLineAndColumnAndWritesNothing) {
  const BadCase& c = GetParam();
  TempDir dir;
  Store store(dir.db());
  import_csv(store, test_data("paper-table1.csv"), {.tool_version = "t"});  // something there
  const auto file = dir.write("bad.csv", c.content);
  try {
    import_csv(store, file, {.tool_version = "t"});
    FAIL() << "imported a bad file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.column(), c.column) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
  }
  EXPECT_EQ(store.sessions().size(), 1u);
  EXPECT_EQ(count_rows(store, "reading_blocks"), 1);  // the 8 readings of the first file
  EXPECT_EQ(store.session(1).readings, 8);
}

std::string bad_case_name(const ::testing::TestParamInfo<BadCase>& param) {
  return param.param.name;
}

const std::string kRow = "a,fit,0,0,0,1,2,3,4,5,6\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, CsvImportBad,
    ::testing::Values(
        BadCase{"MissingColumn",
                "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y\n" + kRow, 1,
                0, "missing column meas_z"},
        BadCase{"MissingReference",
                "label,set,phi_deg,gamma_deg,theta_deg,meas_x,meas_y,meas_z\na,fit,0,0,0,4,5,6\n",
                1, 0, "missing column ref_x (or ref_total)"},
        BadCase{"PartialReferenceVector",
                "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_z,meas_x,meas_y,meas_z\n", 1, 0,
                "missing column ref_y"},
        BadCase{"BothReferenceForms",
                "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y,meas_z,"
                "ref_total\n",
                1, 12, "both ref_total and ref_x"},
        BadCase{"DuplicateColumn",
                "label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,"
                "meas_x,meas_y,meas_z,set\n",
                1, 12, "duplicate column 'set' (first at column 2)"},
        BadCase{"UnknownColumn",
                "# header follows\nlabel,set,phi_deg,gamma_deg,theta_deg,ref_x,"
                "ref_y,ref_z,meas_x,meas_y,meas_z,meas_zz\n",
                2, 12, "unknown column 'meas_zz'"},
        BadCase{"EmptyColumnName", "label,,set\n", 1, 2, "empty column name"},
        BadCase{"TooFewFields", kHeader + kRow + "b,fit,0,0,0,1,2,3,4,5\n", 3, 11,
                "expected 11 fields as in the header, found 10"},
        BadCase{"TooManyFields", kHeader + "b,fit,0,0,0,1,2,3,4,5,6,7\n", 2, 12, "found 12"},
        BadCase{"NonNumeric", kHeader + "a,fit,0,0,0,1,2,3,4,5,six\n", 2, 11,
                "meas_z: 'six' is not a number"},
        BadCase{"TrailingGarbage", kHeader + "a,fit,0,0,12abc,1,2,3,4,5,6\n", 2, 5,
                "theta_deg: '12abc' is not a number"},
        BadCase{"DoubleSign", kHeader + "a,fit,+-1,0,0,1,2,3,4,5,6\n", 2, 3, "not a number"},
        BadCase{"EmptyValue", kHeader + "a,fit,0,0,0,1,,3,4,5,6\n", 2, 7, "ref_y: empty value"},
        BadCase{"NaN", kHeader + "a,fit,0,0,0,1,nan,3,4,5,6\n", 2, 7, "ref_y: 'nan' is not finite"},
        BadCase{"Infinity", kHeader + "a,fit,0,0,0,1,2,3,-inf,5,6\n", 2, 9, "is not finite"},
        BadCase{"OutOfRange", kHeader + "a,fit,0,0,0,1,2,1e999,4,5,6\n", 2, 8, "out of range"},
        BadCase{"DuplicateLabel",
                kHeader + kRow + "\n# c\nb,fit,0,0,0,1,2,3,4,5,6\na,test,0,0,0,1,2,3,4,5,6\n", 6, 1,
                "duplicate label 'a' (first on line 2)"},
        // A repeat is reported where it is reached: before a later problem, after an earlier
        // one, and before one further right on its own row; the earliest repeat first.
        BadCase{"DuplicateLabelBeforeABadNumber",
                kHeader + kRow + "a,fit,0,0,0,1,2,3,4,5,6\nb,fit,0,0,0,1,2,3,4,5,x\n", 3, 1,
                "duplicate label 'a' (first on line 2)"},
        BadCase{"BadNumberBeforeADuplicateLabel",
                kHeader + kRow + "b,fit,0,0,0,1,2,3,4,5,x\na,fit,0,0,0,1,2,3,4,5,6\n", 3, 11,
                "meas_z: 'x' is not a number"},
        BadCase{"DuplicateLabelLeftOfABadNumberOnItsRow",
                kHeader + kRow + "a,fit,0,0,0,1,2,3,4,5,x\n", 3, 1,
                "duplicate label 'a' (first on line 2)"},
        BadCase{"BadNumberLeftOfADuplicateLabelOnItsRow",
                "meas_z,label,set,phi_deg,gamma_deg,theta_deg,ref_x,ref_y,ref_z,meas_x,meas_y\n"
                "6,a,fit,0,0,0,1,2,3,4,5\nx,a,fit,0,0,0,1,2,3,4,5\n",
                3, 1, "meas_z: 'x' is not a number"},
        BadCase{"TheEarliestOfTwoRepeats",
                kHeader + "b,fit,0,0,0,1,2,3,4,5,6\n" + kRow + "c,fit,0,0,0,1,2,3,4,5,6\n" +
                    "a,fit,0,0,0,1,2,3,4,5,6\n" + "b,fit,0,0,0,1,2,3,4,5,6\n",
                5, 1, "duplicate label 'a' (first on line 3)"},
        BadCase{"UnknownSet", kHeader + "a,train,0,0,0,1,2,3,4,5,6\n", 2, 2,
                "unknown set 'train' (expected fit or test)"},
        BadCase{"EmptyLabel", kHeader + " ,fit,0,0,0,1,2,3,4,5,6\n", 2, 1, "label is empty"},
        BadCase{"NonPositiveTotal",
                "label,set,phi_deg,gamma_deg,theta_deg,ref_total,meas_x,meas_y,meas_z\n"
                "a,fit,0,0,0,-5,1,2,3\n",
                2, 6, "ref_total must be positive"},
        BadCase{"Quoted", kHeader + "\"a\",fit,0,0,0,1,2,3,4,5,6\n", 2, 1, "quoted"},
        BadCase{"EmptyFile", "", 0, 0, "no readings"},
        BadCase{"OnlyCommentsAndBlanks", "\xEF\xBB\xBF\r\n# nothing\n\n", 0, 0, "no readings"},
        BadCase{"HeaderOnly", kHeader, 0, 0, "no readings"},
        // Issue 10: values outside any physical range, labels of invalid UTF-8, a cut-off file.
        BadCase{"FieldOutOfRange", kHeader + "a,fit,0,0,0,1,2,3,4e7,5,6\n", 2, 9,
                "meas_x: '4e7' is outside +-1e+07 nT"},
        BadCase{"HugeField", kHeader + "a,fit,0,0,0,1,2,3,4,5,1e308\n", 2, 11, "outside"},
        BadCase{"AngleOutOfRange", kHeader + "a,fit,0,-3600.5,0,1,2,3,4,5,6\n", 2, 4,
                "gamma_deg: '-3600.5' is outside +-3600 degrees"},
        BadCase{"InvalidUtf8Label", kHeader + "a\xff,fit,0,0,0,1,2,3,4,5,6\n", 2, 1,
                "label is not valid UTF-8"},
        BadCase{"OverlongUtf8Label", kHeader + "\xC0\xAF,fit,0,0,0,1,2,3,4,5,6\n", 2, 1,
                "not valid UTF-8"},
        BadCase{"TruncatedUtf8Label", kHeader + "ab\xE2\x82,fit,0,0,0,1,2,3,4,5,6\n", 2, 1,
                "not valid UTF-8"},
        BadCase{"CutOffLastLine",
                kHeader + "a,fit,0,0,0,1,2,3,4,5,36443\nb,fit,0,0,0,1,2,3,4,5,42141\n"
                          "c,fit,0,0,0,1,2,3,4,5,385",
                4, 11, "looks cut off"}),
    bad_case_name);

}  // namespace
}  // namespace rig::db
