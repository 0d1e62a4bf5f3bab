#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "es/core/error.hpp"
#include "es/eval/tables.hpp"

namespace {

std::filesystem::path write_temp(const std::string& name, const std::string& content) {
  const auto path = std::filesystem::temp_directory_path() / ("es_test_eval_" + name);
  std::ofstream(path) << content;
  return path;
}

const es::io::Catalog& catalog() {
  static const es::io::Catalog c = es::io::Catalog::load_default();
  return c;
}

}  // namespace

TEST(Tables, ComparesAtThePapersTwoDecimals) {
  using es::eval::Better;
  EXPECT_EQ(es::eval::compare_to_paper(0.2868, 0.29), Better::Tie);
  EXPECT_EQ(es::eval::compare_to_paper(0.2844, 0.29), Better::Ours);
  EXPECT_EQ(es::eval::compare_to_paper(0.2951, 0.29), Better::Paper);
}

TEST(Tables, Table1MarksTheBetterAndKeepsThePapersColumns) {
  const std::vector<es::eval::SequenceScore> scores = {{"dynamic_6dof", 0.2868, 0.0235, {}, {}},
                                                       {"boxes_6dof", 0.3100, 0.0400, {}, {}}};
  const std::string md = es::eval::table1_markdown(scores, catalog());
  // dynamic_6dof: 0.29 ties 0.29 (both bold); 0.02 ties 0.02; state of the art 0.56, 0.41.
  EXPECT_NE(md.find("| dynamic_6dof | **0.29** | **0.29** | 0.56 | **0.02** | **0.02** | 0.41 |"), std::string::npos)
      << md;
  // boxes_6dof: paper better in position (0.29 < 0.31), ours better in yaw (0.04 < 0.05).
  EXPECT_NE(md.find("| boxes_6dof | 0.31 | **0.29** | 0.36 | **0.04** | 0.05 | 0.11 |"), std::string::npos) << md;
  // A sequence without a score keeps the paper's columns.
  EXPECT_NE(md.find("| hdr_boxes | - | 0.27 | 0.59 | - | 0.02 | 0.20 |"), std::string::npos) << md;

  const std::string csv = es::eval::table1_csv(scores, catalog());
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "sequence,position_pct_ours,position_pct_proposed,position_pct_state_of_the_art,better_position,"
            "yaw_deg_per_m_ours,yaw_deg_per_m_proposed,yaw_deg_per_m_state_of_the_art,better_yaw");
  EXPECT_NE(csv.find("\nboxes_6dof,0.3100,0.29,0.36,paper,0.0400,0.05,0.11,ours\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\nhdr_boxes,,0.27,0.59,,,0.02,0.20,\n"), std::string::npos) << csv;
  EXPECT_THROW(es::eval::table1_csv({{"nowhere", 1, 1, {}, {}}}, catalog()), std::invalid_argument);
}

TEST(Tables, Table1OverDrawsPrintsTheMedianWithItsRangeAndMarksMedians) {
  es::eval::SequenceScore boxes{"boxes_6dof", 0.41, 0.04, es::eval::ScoreRange{0.33, 0.52}, es::eval::ScoreRange{0.03, 0.06}};
  const std::string md = es::eval::table1_markdown({boxes}, catalog());
  // The paper's 0.29 beats the median 0.41 although the lowest draw (0.33) is near it; the yaw
  // median 0.04 beats the paper's 0.05.
  EXPECT_NE(md.find("| boxes_6dof | 0.41 [0.33\u20130.52] | **0.29** | 0.36 | **0.04** [0.03\u20130.06] | 0.05 | 0.11 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("the median [lowest"), std::string::npos) << md;
  const std::string csv = es::eval::table1_csv({boxes}, catalog());
  EXPECT_NE(csv.find(",position_pct_ours_low,position_pct_ours_high,yaw_deg_per_m_ours_low,yaw_deg_per_m_ours_high\n"),
            std::string::npos)
      << csv;
  EXPECT_NE(csv.find("\nboxes_6dof,0.4100,0.29,0.36,paper,0.0400,0.05,0.11,ours,0.3300,0.5200,0.0300,0.0600\n"),
            std::string::npos)
      << csv;
}

TEST(Tables, Table2FromTheCatalogIncludingTheUavFlight) {
  const std::string md = es::eval::table2_markdown(catalog());
  EXPECT_NE(md.find("| dynamic_6dof | time_and_number | 30 | 0 | rectify | step | 0.2 | 10000 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| uav_flight | time_and_number | 30 | 200 | rectify | step | 0.5 | 20000 |"), std::string::npos)
      << md;
  const std::string csv = es::eval::table2_csv(catalog());
  EXPECT_NE(csv.find("\nposter_translation,time_and_number,30,0,rectify,step,0.33,10000\n"), std::string::npos)
      << csv;
}

TEST(ScoresCsv, ReadsTheNeededColumnsAndIgnoresOthers) {
  const auto path = write_temp("scores.csv",
                               "run,sequence,mean_yaw_error_deg_per_m,mean_position_error_pct,notes\n"
                               "a,dynamic_6dof,0.0235,0.2868,x\n"
                               "b,poster_translation,0.0358,0.1321,y\n");
  const auto scores = es::eval::read_scores_csv(path, catalog());
  ASSERT_EQ(scores.size(), 2u);
  EXPECT_EQ(scores[1].sequence, "poster_translation");
  EXPECT_DOUBLE_EQ(scores[1].position_pct, 0.1321);
  EXPECT_DOUBLE_EQ(scores[1].yaw_deg_per_m, 0.0358);
}

TEST(ScoresCsv, BadInputIsAnInputErrorWithTheLine) {
  const std::string header = "sequence,mean_position_error_pct,mean_yaw_error_deg_per_m\n";
  const auto line_of = [](const std::string& name, const std::string& content) -> std::size_t {
    try {
      es::eval::read_scores_csv(write_temp(name, content), catalog());
    } catch (const es::InputError& e) {
      return e.line() + 1000;  // distinguishes line 0 (whole file) from "no error"
    }
    return 0;
  };
  EXPECT_EQ(line_of("unknown.csv", header + "dynamic_6dof,1,1\nmoon_6dof,1,1\n"), 1003u);
  EXPECT_EQ(line_of("number.csv", header + "dynamic_6dof,abc,1\n"), 1002u);
  EXPECT_EQ(line_of("short.csv", header + "dynamic_6dof,1\n"), 1002u);
  EXPECT_EQ(line_of("repeat.csv", header + "dynamic_6dof,1,1\ndynamic_6dof,2,2\n"), 1003u);
  EXPECT_EQ(line_of("column.csv", "sequence,mean_position_error_pct\ndynamic_6dof,1\n"), 1001u);
  EXPECT_EQ(line_of("empty.csv", "# nothing\n"), 1000u);
}
