#include "core/error.hpp"
#include "ecg/ecg_csv.hpp"
#include "ecg/median_beat.hpp"
#include "ecg/r_peaks.hpp"
#include "ecg/wfdb.hpp"
#include "ecg_test_signals.hpp"
#include "test_helpers.hpp"

#include <filesystem>
#include <gtest/gtest.h>

using namespace beatfield;

namespace {

const std::filesystem::path kMeasured = std::filesystem::path(BEATFIELD_SHARED_DATA) / "measured";

#define REQUIRE_MEASURED()                                                                         \
  if (!std::filesystem::exists(kMeasured)) GTEST_SKIP() << "no shared data at " << kMeasured

std::string error_of(const std::filesystem::path& record) {
  try {
    ecg::read_wfdb(record);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A copy of a shared record in a writable folder.
std::filesystem::path copy_record(const std::filesystem::path& dir, const std::string& rec,
                                  const char* data_ext) {
  for (const char* ext : {".hea", data_ext}) {
    std::filesystem::copy_file(kMeasured / (rec + ext),
                               dir / (std::filesystem::path(rec).filename().string() + ext));
    std::filesystem::permissions(dir / (std::filesystem::path(rec).filename().string() + ext),
                                 std::filesystem::perms::owner_read |
                                     std::filesystem::perms::owner_write);
  }
  return dir / std::filesystem::path(rec).filename();
}

} // namespace

TEST(LeadNames, AreNormalised) {
  EXPECT_EQ(ecg::normalise_lead_name("i"), "I");
  EXPECT_EQ(ecg::normalise_lead_name("DII"), "II");
  EXPECT_EQ(ecg::normalise_lead_name("lead III"), "III");
  EXPECT_EQ(ecg::normalise_lead_name("AVR"), "aVR");
  EXPECT_EQ(ecg::normalise_lead_name("avl"), "aVL");
  EXPECT_EQ(ecg::normalise_lead_name("v1"), "V1");
  EXPECT_EQ(ecg::normalise_lead_name("vx"), std::nullopt);
}

TEST(Wfdb, PtbFormat16MatchesHeaderChecksumsAndStatedRange) {
  REQUIRE_MEASURED();
  // The reader verifies every checksum and initial value of the header, so reading is the check;
  // the lead II range is the one stated in the data README.
  const ecg::EcgRecord r = ecg::read_wfdb(kMeasured / "ptbdb_s0010_re/s0010_re.hea");
  EXPECT_EQ(r.leads.size(), 15u);
  EXPECT_EQ(r.num_samples(), 38400);
  EXPECT_EQ(r.fs_hz, 1000);
  const ecg::EcgRecord t = r.twelve_leads();
  EXPECT_NEAR(t.mV.col(1).minCoeff(), -0.684, 5e-4);
  EXPECT_NEAR(t.mV.col(1).maxCoeff(), 0.550, 5e-4);
}

TEST(Wfdb, PtbXlMatLayoutWithByteOffset) {
  REQUIRE_MEASURED();
  const ecg::EcgRecord r = ecg::read_wfdb(kMeasured / "ptbxl_cinc2021/HR06004");
  EXPECT_EQ(r.num_samples(), 5000);
  EXPECT_EQ(r.fs_hz, 500);
  EXPECT_EQ(r.leads[3], "aVR");
  EXPECT_NEAR(r.mV.col(1).minCoeff(), -0.245, 5e-4);
  EXPECT_NEAR(r.mV.col(1).maxCoeff(), 1.182, 5e-4);
  EXPECT_NEAR(
      ecg::read_wfdb(kMeasured / "ptbxl_cinc2021/HR06007.hea").twelve_leads().mV.col(1).maxCoeff(),
      1.587, 5e-4);
}

TEST(Wfdb, TruncatedDataAndChecksumMismatchAreClearErrors) {
  REQUIRE_MEASURED();
  const auto dir = test::temp_dir("wfdb");
  const auto rec = copy_record(dir, "ptbxl_cinc2021/HR06004", ".mat");
  std::string bytes = test::read_text(dir / "HR06004.mat");
  test::write_text(dir / "HR06004.mat", bytes.substr(0, bytes.size() / 2));
  std::string e = error_of(rec);
  EXPECT_NE(e.find("HR06004.mat"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  bytes[1000] ^= 0x10; // one sample changed: the checksum no longer matches
  test::write_text(dir / "HR06004.mat", bytes);
  e = error_of(rec);
  EXPECT_NE(e.find("checksum"), std::string::npos) << e;
  EXPECT_NE(e.find("HR06004.hea"), std::string::npos) << e;
  test::write_text(dir / "bad.hea", "bad 12 500 5000\nbad.dat 16 1000/mV 16 0 0 0 0 I\n");
  EXPECT_NE(error_of(dir / "bad").find("12 signals but 1"), std::string::npos);
  test::write_text(dir / "fmt.hea", "fmt 1 500 10\nfmt.dat 80 1000/mV 16 0 0 0 0 I\n");
  EXPECT_NE(error_of(dir / "fmt").find("format 80 is not supported"), std::string::npos);
}

TEST(Wfdb, Format212AndWriterRoundTrip) {
  const auto dir = test::temp_dir("wfdb");
  // Two signals, three frames, in format 212 (pairs of 12-bit samples in 3 bytes), gain 200 adu/mV.
  const int s[6] = {100, -200, 2047, -2048, 0, 5};
  std::string dat;
  for (int k = 0; k < 6; k += 2) {
    const unsigned a = s[k] & 0xFFF, b = s[k + 1] & 0xFFF;
    dat += static_cast<char>(a & 0xFF);
    dat += static_cast<char>(((a >> 8) & 0x0F) | ((b >> 8) << 4));
    dat += static_cast<char>(b & 0xFF);
  }
  test::write_text(dir / "r.dat", dat);
  test::write_text(
      dir / "r.hea",
      "r 2 360 3\nr.dat 212 200 12 0 100 2147 0 MLII\nr.dat 212 200 12 0 -200 -2243 0 V5\n");
  const ecg::EcgRecord r = ecg::read_wfdb(dir / "r");
  EXPECT_DOUBLE_EQ(r.mV(1, 0), 2047 / 200.0);
  EXPECT_DOUBLE_EQ(r.mV(1, 1), -2048 / 200.0);
  EXPECT_DOUBLE_EQ(r.mV(2, 1), 5 / 200.0);
  // Writer: format 16 at 1 uV; reading back loses at most half a microvolt.
  ecg::EcgRecord syn = test::synthetic_ecg(500, 2000, {400, 900, 1400});
  ecg::write_wfdb(dir / "syn", syn);
  const ecg::EcgRecord back = ecg::read_wfdb(dir / "syn.hea");
  EXPECT_EQ(back.leads, syn.leads);
  EXPECT_LE((back.mV - syn.mV).cwiseAbs().maxCoeff(), 0.5e-3 + 1e-12);
}

TEST(EcgCsv, RoundTripAndErrors) {
  const auto dir = test::temp_dir("csv");
  ecg::EcgRecord syn = test::synthetic_ecg(1000, 900, {400});
  syn.t0_ms = 270; // a record that starts late (a restarted beat) keeps its time axis
  ecg::write_ecg_csv(dir / "leads.csv", syn);
  const ecg::EcgRecord back = ecg::read_ecg_csv(dir / "leads.csv");
  EXPECT_NEAR(back.fs_hz, 1000, 1e-9);
  EXPECT_NEAR(back.t0_ms, 270, 1e-9);
  EXPECT_LT((back.mV - syn.mV).cwiseAbs().maxCoeff(), 1e-8);
  test::write_text(dir / "gap.csv", "time_ms,I\n0,1\n1,2\n3,3\n");
  EXPECT_THROW(ecg::read_ecg_csv(dir / "gap.csv"), Error);
  test::write_text(dir / "short.csv", "time_ms,I,II\n0,1,2\n1,2\n");
  try {
    ecg::read_ecg_csv(dir / "short.csv");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("short.csv: row 3"), std::string::npos) << e.what();
  }
}

TEST(MeasuredEcg, RPeaksAndHeartRateOnTheSinusRhythmRecords) {
  REQUIRE_MEASURED();
  for (const char* rec :
       {"ptbxl_cinc2021/HR06004", "ptbxl_cinc2021/HR06007", "ptbdb_s0010_re/s0010_re"}) {
    const ecg::EcgRecord r = ecg::read_wfdb(kMeasured / rec).twelve_leads();
    const std::vector<int> peaks = ecg::detect_r_peaks(r);
    const double hr = ecg::heart_rate_bpm(peaks, r.fs_hz);
    EXPECT_GT(hr, 45) << rec;
    EXPECT_LT(hr, 110) << rec;
    // Sinus rhythm: the beat count matches duration x rate within one beat at each end.
    EXPECT_NEAR(static_cast<double>(peaks.size()), r.duration_s() * hr / 60.0, 2.0) << rec;
    // RR intervals are regular (no missed or doubled beats): all within 25% of the median.
    for (size_t k = 1; k < peaks.size(); ++k)
      EXPECT_NEAR((peaks[k] - peaks[k - 1]) / r.fs_hz, 60.0 / hr, 0.25 * 60.0 / hr)
          << rec << " beat " << k;
    const ecg::MedianBeat m = ecg::median_beat(r, peaks);
    EXPECT_GE(m.beats_used, static_cast<int>(peaks.size()) - 4) << rec;
  }
}
