// End-to-end tests of the opapack command: exit codes, one-line errors, outputs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <signal.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include "opapack/geometry/mesh_io.hpp"
#include "test_support.hpp"

namespace opapack {
namespace {

using nlohmann::json;
using test::run_opapack;

class Cli : public ::testing::Test {
 protected:
  test::TempDir home;
  test::CommandResult run(const std::string& args) { return run_opapack(args, home.path()); }
  static void expect_one_line_error(const test::CommandResult& r, int code, const std::string& fragment) {
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
};

const char* kHeader = "id,name,category,subset,mesh,soft,sharp,fragile,density_level,medicine,edible,household_chemical,ignition,flammable,outer_material,inner_material\n";

TEST_F(Cli, HelpAndVersion) {
  for (const char* args : {"--help", "pack --help", "eval --help", "catalog --help", "catalog import --help"}) {
    const auto r = run(args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args;
  }
  EXPECT_EQ(run("--version").exit_code, 0);
  EXPECT_EQ(run("").exit_code, 2);
  EXPECT_EQ(run("pack --no-such-option").exit_code, 2);
}

TEST_F(Cli, PackTwiceWithTheSameSeedGivesIdenticalPlacements) {
  ASSERT_EQ(run("pack --subset all --method hm --seed 7 --out '" + (home / "a.json").string() + "'").exit_code, 0);
  ASSERT_EQ(run("pack --subset all --method hm --seed 7 --out '" + (home / "b.json").string() + "'").exit_code, 0);
  const json a = json::parse(test::read_file(home / "a.json")), b = json::parse(test::read_file(home / "b.json"));
  EXPECT_EQ(a["placements"], b["placements"]);
  EXPECT_EQ(a["method"], "hm");
  const auto& p = a["placements"][0];
  for (const char* field : {"object", "orientation", "position_m", "z_m", "pose"}) EXPECT_TRUE(p.contains(field)) << field;
}

TEST_F(Cli, EvalWritesTheReportAndPrintsATable) {
  const auto r = run("eval --subset kitchen --methods dbl,hm --sequences 4 --sequence-length 20 --seed 3 --physics none --out '" +
                     (home / "r.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("compactness"), std::string::npos);
  EXPECT_EQ(r.err, "");  // no progress bar when stderr is not a terminal
  const json report = json::parse(test::read_file(home / "r.json"));
  EXPECT_TRUE(report["methods"]["hm"]["compactness"].is_number());
  EXPECT_EQ(report["methods"]["dbl"]["sequences"].size(), 4u);
}

TEST_F(Cli, PhysicsModeReportsFallenMovedAndContactPressure) {
  const auto pack = run("pack --subset kitchen --method minz --seed 2 --sequence-length 15 --physics bullet --out '" +
                        (home / "p.json").string() + "'");
  ASSERT_EQ(pack.exit_code, 0) << pack.err;
  EXPECT_NE(pack.out.find("physics bullet:"), std::string::npos) << pack.out;
  const json result = json::parse(test::read_file(home / "p.json"));
  EXPECT_TRUE(result["metrics"]["fallen"].is_number());
  EXPECT_TRUE(result["metrics"]["moved"].is_number());
  const auto eval = run("eval --subset kitchen --methods dbl,hm --sequences 2 --sequence-length 15 --seed 3 --physics bullet --out '" +
                        (home / "e.json").string() + "'");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_NE(eval.out.find("contact frag (kg)"), std::string::npos);
  const json report = json::parse(test::read_file(home / "e.json"));
  for (const char* field : {"fallen", "moved", "pressure_fragile_contact_kg"}) EXPECT_TRUE(report["methods"]["hm"][field].is_number()) << field;
  const auto& row = report["methods"]["hm"]["sequences"][0];
  ASSERT_TRUE(row["settled_poses"].is_array());
  EXPECT_EQ(row["settled_poses"].size(), static_cast<std::size_t>(row["objects_packed"].get<int>() + row["fallen"].get<int>()));
  EXPECT_EQ(row["settled_poses"][0]["quaternion_wxyz"].size(), 4u);
}

TEST_F(Cli, RecognizeLabelsACsvAndABadRowLeavesTheEarlierOutputWhole) {
  test::write_file(home / "objects.csv", "name,length_cm,width_cm,height_cm\nchef's knife,32,5,2\n1 L bottle of bleach,10,7,25\n");
  const std::string out = (home / "labels.csv").string();
  const auto r = run("recognize --in '" + (home / "objects.csv").string() + "' --out '" + out + "' --explain");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string labels = test::read_file(out);
  EXPECT_NE(labels.find("name,soft,sharp,fragile,density_level,medicine,edible,household_chemical,ignition,flammable,outer_material,inner_material,confidence,rationale"), std::string::npos);
  EXPECT_NE(labels.find("chef's knife,0,1,0,5"), std::string::npos) << labels;
  EXPECT_NE(labels.find("1 L bottle of bleach,0,0,0,2,0,0,1,0,0,plastic,water"), std::string::npos) << labels;
  test::write_file(home / "bad.csv", "name,length_cm,width_cm,height_cm\nceramic mug,12,8,10\nspoon,abc,3,2\n");
  expect_one_line_error(run("recognize --in '" + (home / "bad.csv").string() + "' --out '" + out + "'"), 3,
                        "bad.csv:3: column 'length_cm' value 'abc' is not a finite number");
  EXPECT_EQ(test::read_file(out), labels);  // the earlier output is untouched, not replaced by a partial one
  for (const char* size : {"0", "-3", "1e308"}) {
    test::write_file(home / "size.csv", std::string("name,length_cm,width_cm,height_cm\nmug,12,") + size + ",10\n");
    expect_one_line_error(run("recognize --in '" + (home / "size.csv").string() + "' --out '" + out + "'"), 3,
                          "size.csv:2: column 'width_cm' value '" + std::string(size) + "' is not a size in cm");
  }
  EXPECT_EQ(test::read_file(out), labels);
  expect_one_line_error(run("recognize --in '" + (home / "bad.csv").string() + "' --out x.csv --backend oracle"), 2,
                        "unknown recogniser backend 'oracle'");
  expect_one_line_error(run("recognize --in '" + (home / "objects.csv").string() + "' --out x.csv --backend vlm --model m"), 2,
                        "VLM endpoint '' must start with http:// or https://");
  // Nothing listens on port 9 of loopback: the run fails cleanly, naming the endpoint.
  expect_one_line_error(run("recognize --in '" + (home / "objects.csv").string() + "' --out '" + (home / "v.csv").string() +
                            "' --backend vlm --endpoint http://127.0.0.1:9/v1 --model m --retries 0 --timeout-s 1"),
                        5, "http://127.0.0.1:9/v1: no answer");
  test::write_file(home / "nocols.csv", "name\nmug\n");
  expect_one_line_error(run("recognize --in '" + (home / "nocols.csv").string() + "' --out x.csv"), 3, "missing column(s) 'length_cm'");
}

// A malformed lexicon of words WordNet lacks stops the run before anything is written, naming
// the file and the line.
TEST_F(Cli, RecognizeWithAMalformedLexiconIsOneLineNamingIt) {
  const auto data = home / "data";
  std::filesystem::create_directories(data);
  std::filesystem::copy(std::filesystem::path(OPAPACK_SOURCE_DIR) / "data" / "recognition", data / "recognition",
                        std::filesystem::copy_options::recursive);
  test::write_file(data / "recognition" / "lexicon.csv", "word,means\nearbud,earphone\nhalloumi\n");
  test::write_file(home / "objects.csv", "name,length_cm,width_cm,height_cm\npair of earbuds,6,5,3\n");
  const std::string out = (home / "labels.csv").string();
  const char* saved = std::getenv("OPAPACK_DATA");
  const std::string saved_value = saved ? saved : "";
  ::setenv("OPAPACK_DATA", data.c_str(), 1);
  const auto r = run("recognize --in '" + (home / "objects.csv").string() + "' --out '" + out + "'");
  saved ? ::setenv("OPAPACK_DATA", saved_value.c_str(), 1) : ::unsetenv("OPAPACK_DATA");
  expect_one_line_error(r, 3, "lexicon.csv:3: row has 1 cells, the header has 2");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(Cli, RecognizeScoresOneSplitAgainstItsLabels) {
  const std::string header =
      "name,length_cm,width_cm,height_cm,outer_material,inner_material,soft,sharp,fragile,density_level,medicine,edible,"
      "household_chemical,ignition,flammable,split\n";
  // The knife is labelled right, the bleach wrongly as edible (the recogniser will disagree).
  test::write_file(home / "set.csv", header + "chef's knife,32,5,2,steel,steel,0,1,0,5,0,0,0,0,0,test\n"
                                                "bottle of bleach,10,7,25,plastic,water,0,0,0,2,0,1,1,0,0,test\n"
                                                "ceramic mug,12,8,10,ceramic,air,0,0,1,4,0,0,0,0,0,dev\n");
  const std::string score = (home / "score.json").string();
  const auto r = run("recognize --in '" + (home / "set.csv").string() + "' --out '" + (home / "l.csv").string() +
                     "' --split test --score '" + score + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 objects: soft 100.0% sharp 100.0%"), std::string::npos) << r.out;
  const auto j = json::parse(test::read_file(score));
  EXPECT_EQ(j.at("objects").get<int>(), 2);
  EXPECT_EQ(j.at("split").get<std::string>(), "test");
  EXPECT_DOUBLE_EQ(j.at("flags").at("edible").at("accuracy").get<double>(), 0.5);
  EXPECT_EQ(j.at("flags").at("edible").at("fn").get<int>(), 1);
  ASSERT_EQ(j.at("worst").size(), 1u);
  EXPECT_EQ(j.at("worst")[0].at("name").get<std::string>(), "bottle of bleach");
  EXPECT_EQ(test::read_file(home / "l.csv").find("ceramic mug"), std::string::npos);  // the dev row is left out
  // A split needs a split column; a score needs the label columns.
  test::write_file(home / "names.csv", "name,length_cm,width_cm,height_cm\nmug,12,8,10\n");
  expect_one_line_error(run("recognize --in '" + (home / "names.csv").string() + "' --out x.csv --split test"), 3,
                        "missing column(s) 'split'");
  expect_one_line_error(run("recognize --in '" + (home / "names.csv").string() + "' --out x.csv --score s.json"), 3,
                        "missing column(s) 'outer_material'");
}

TEST_F(Cli, RecognizeReadsMeshesAndMassesAsEvidence) {
  // A closed 10 cm cube, 1 kg: the name guesses plastic, the mass says 1 g/cm3.
  test::write_file(home / "cube.obj",
                   "v 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nv 0 0 0.1\nv 0.1 0 0.1\nv 0.1 0.1 0.1\nv 0 0.1 0.1\n"
                   "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  test::write_file(home / "objects.csv", "name,length_cm,width_cm,height_cm,mesh,mass_kg\nzorblax,10,10,10,cube.obj,7.8\n");
  const std::string out = (home / "labels.csv").string();
  const auto r = run("recognize --in '" + (home / "objects.csv").string() + "' --out '" + out + "' --explain");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(test::read_file(out).find("7.8 kg over 1e+03 cm3 is 7.80 g/cm3"), std::string::npos) << test::read_file(out);
  EXPECT_NE(test::read_file(out).find("zorblax,0,0,0,5"), std::string::npos) << test::read_file(out);
  test::write_file(home / "bad.csv", "name,length_cm,width_cm,height_cm,mesh,mass_kg\nzorblax,10,10,10,cube.obj,-1\n");
  // A failed run writes nothing.
  const std::string failed = (home / "failed.csv").string();
  expect_one_line_error(run("recognize --in '" + (home / "bad.csv").string() + "' --out '" + failed + "'"), 3,
                        "bad.csv:2: column 'mass_kg' value '-1' is not a positive mass");
  test::write_file(home / "missing.csv", "name,length_cm,width_cm,height_cm,mesh\nzorblax,10,10,10,nowhere.obj\n");
  expect_one_line_error(run("recognize --in '" + (home / "missing.csv").string() + "' --out '" + failed + "'"), 3, "nowhere.obj");
  EXPECT_FALSE(std::filesystem::exists(failed));
}

// Small enough to checkpoint within seconds.
const char* kTinyTraining =
    "train --method opa --subset kitchen --sequence-length 20 --envs 2 --batch 8 --warmup 16 --replay 200 --workers 1 "
    "--checkpoint-minutes 0.02 --log-seconds 1 --hours 1 --seed 4";

TEST_F(Cli, TrainingKilledMidRunResumesFromItsCheckpoint) {
  const auto out = home / "run";
  const std::string train = std::string(kTinyTraining) + " --out '" + out.string() + "'";
  // Start, wait for the first checkpoint and a little more, then kill -9.
  const std::string script = "OPAPACK_HOME='" + home.path().string() + "' '" OPAPACK_BINARY "' " + train +
                             " > /dev/null 2>&1 & pid=$!; for i in $(seq 600); do [ -f '" + (out / "train.json").string() +
                             "' ] && break; sleep 0.1; done; sleep 2; kill -9 $pid; wait $pid 2>/dev/null; exit 0";
  ASSERT_EQ(std::system(script.c_str()), 0);
  ASSERT_TRUE(std::filesystem::exists(out / "checkpoint.pt"));
  const auto before = json::parse(test::read_file(out / "train.json"));
  const auto steps = before.at("env_steps").get<std::uint64_t>();
  ASSERT_GT(steps, 0u);

  const auto again = run(train);  // without --resume the run is not overwritten
  EXPECT_EQ(again.exit_code, 4) << again.err;
  EXPECT_NE(again.err.find("pass --resume"), std::string::npos) << again.err;

  const auto resumed = run(train + " --resume --max-steps " + std::to_string(steps + 40));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const auto after = json::parse(test::read_file(out / "train.json"));
  EXPECT_GE(after.at("env_steps").get<std::uint64_t>(), steps + 40);
  EXPECT_GE(after.at("learn_steps").get<std::uint64_t>(), before.at("learn_steps").get<std::uint64_t>());
  EXPECT_GT(after.at("elapsed_s").get<double>(), before.at("elapsed_s").get<double>());
  ASSERT_EQ(after.at("runs").size(), 2u);  // both commands that trained it
  EXPECT_LE(after.at("runs")[1].at("from_env_steps").get<std::uint64_t>(), steps);  // from the checkpoint, at most where it was killed
  EXPECT_GT(after.at("runs")[1].at("from_elapsed_s").get<double>(), 0.0);
  EXPECT_NE(after.at("runs")[1].at("command").get<std::string>().find("--resume"), std::string::npos);
  EXPECT_DOUBLE_EQ(after.at("close_distance_m").get<double>(), 0.01);
  expect_one_line_error(run(train + " --resume --close-cm 2"), 3, "close distance 0.010000 m differs from this run's 0.020000 m");
  // The curve stays one increasing series across the kill.
  std::istringstream csv(test::read_file(out / "metrics.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("elapsed_s,env_steps,", 0), 0u);
  double last_elapsed = -1;
  long long last_steps = -1;
  int rows = 0;
  while (std::getline(csv, line)) {
    const double elapsed = std::stod(line.substr(0, line.find(',')));
    const long long env_steps = std::stoll(line.substr(line.find(',') + 1));
    EXPECT_GE(elapsed, last_elapsed) << line;
    EXPECT_GE(env_steps, last_steps) << line;
    last_elapsed = elapsed;
    last_steps = env_steps;
    ++rows;
  }
  EXPECT_GE(rows, 2);

  // The model evaluates under any name, and a method's default model is read from --models.
  const auto report_path = home / "report.json";
  const auto r = run("eval --subset kitchen --sequences 2 --sequence-length 20 --methods hm,mine='" + (out / "model.pt").string() +
                     "' --out '" + report_path.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = json::parse(test::read_file(report_path));
  EXPECT_GT(report.at("methods").at("mine").at("compactness").get<double>(), 0.0);
  std::filesystem::create_directories(home / "models" / "opa");
  std::filesystem::copy_file(out / "model.pt", home / "models" / "opa" / "model.pt");
  EXPECT_EQ(run("pack --subset kitchen --sequence-length 20 --method opa --models '" + (home / "models").string() + "'").exit_code, 0);

  // A folder holding a model but no checkpoint (as the shipped ones in a clone) is never trained over.
  const auto shipped = home / "models" / "opa";
  const std::string model_bytes = test::read_file(shipped / "model.pt");
  const std::string over = std::string(kTinyTraining) + " --out '" + shipped.string() + "'";
  expect_one_line_error(run(over), 4, "already holds a training run (model.pt)");
  expect_one_line_error(run(over + " --resume"), 4, "has model.pt but no checkpoint.pt to resume from");
  EXPECT_EQ(test::read_file(shipped / "model.pt"), model_bytes);
}

TEST_F(Cli, UsageErrorsExitTwo) {
  expect_one_line_error(run("pack --method teleport"), 2,
                        "unknown method 'teleport' (known: firstfit, dbl, minz, hm, irbpp, irbpp-rf, irbpp-rf-ra, opa-prop, opa");
  expect_one_line_error(run("train --method teleport --out x"), 2, "unknown learned method 'teleport'");
  expect_one_line_error(run("train --method opa --out x --hours 0"), 2, "--hours 0.000000 must be positive");
  expect_one_line_error(run("train --method opa --out x --close-cm 0"), 2, "close distance 0.000000 m must be positive");
  expect_one_line_error(run("pack --close-cm 1cm"), 2, "--close-cm: '1cm' is not a length in cm");
  expect_one_line_error(run("pack --sequence-length many"), 2, "--sequence-length: 'many' is not a whole number");
  expect_one_line_error(run("pack --method opa --models '" + home.path().string() + "'"), 3, "opa/model.pt: no model file here");
  expect_one_line_error(run("eval --methods hm,nope --sequences 1"), 2, "unknown method 'nope'");
  expect_one_line_error(run("pack --subset garden"), 2, "unknown or empty subset 'garden'");
  expect_one_line_error(run("pack --container-cm 3,3,3"), 2, "container 3.0 x 3.0 x 3.0 cm is too small for every object");
  expect_one_line_error(run("pack --cell-cm 0"), 2, "container cell size 0");
  expect_one_line_error(run("pack --physics warp"), 2, "unknown physics mode 'warp'");
  expect_one_line_error(run("pack --physics bullet --restitution 3"), 2, "physics restitution 3.000000 must be in 0..1");
  expect_one_line_error(run("catalog show no_such_thing"), 2, "unknown object id 'no_such_thing'");
  expect_one_line_error(run("cell run --methods dbl,teleport"), 2, "unknown method 'teleport'");
  expect_one_line_error(run("cell run --occlusion-rate 1"), 2, "occlusion fault rate 1 is outside [0, 1)");
  expect_one_line_error(run("cell run --sequences 0"), 2, "cell run sequences 0 is outside 1..100000");
  expect_one_line_error(run("cell run --methods dbl"), 2, "unknown or empty subset 'ycb'");  // not imported in this home
  expect_one_line_error(run("cell"), 2, "subcommand");
}

TEST_F(Cli, BadInputFilesExitThreeAndNameTheProblem) {
  geometry::save_obj(test::box_mesh({0.05, 0.04, 0.03}), home / "box.obj");
  test::write_file(home / "nocol.csv", "id,name,mesh\nbox,box,box.obj\n");
  expect_one_line_error(run("catalog import --dir '" + home.path().string() + "' --properties '" + (home / "nocol.csv").string() + "'"), 3,
                        "nocol.csv: missing column(s) 'category'");
  test::write_file(home / "nan.obj", "v 0 0 0\nv nan 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  test::write_file(home / "nan.csv", std::string(kHeader) + "n,nan thing,box,kitchen,nan.obj,0,0,0,2,0,0,0,0,0,plastic,air\n");
  expect_one_line_error(run("catalog import --dir '" + home.path().string() + "' --properties '" + (home / "nan.csv").string() + "'"), 3,
                        "has a non-finite coordinate (nan");
  test::write_file(home / "broken.stl", "solid x\nnot a facet\n");
  test::write_file(home / "broken.csv", std::string(kHeader) + "b,broken,box,kitchen,broken.stl,0,0,0,2,0,0,0,0,0,plastic,air\n");
  const auto r = run("catalog import --dir '" + home.path().string() + "' --properties '" + (home / "broken.csv").string() + "'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("broken.stl"), std::string::npos) << r.err;
  test::write_file(home / "bad.json", "{\"format\": \"opapack-catalog\", \"objects\": 3}");
  expect_one_line_error(run("catalog list --catalog '" + (home / "bad.json").string() + "'"), 3, "bad.json: field 'objects' is not a list");
}

// Hard safety with the user's rules: the report records the mode, the rules and every
// sequence's set-aside objects; no sequence has a close avoidance pair, the new pair included.
// A broken rules file exits 3 naming the file, the field and the value, and writes nothing.
TEST_F(Cli, HardSafetyWithRulesAndBadRulesFiles) {
  test::write_file(home / "rules.json", R"({"format": "opapack-rules", "version": 1, "replace_defaults": false,
      "avoid": [{"a": {"property": "soft"}, "b": {"property": "household_chemical"}}]})");
  const auto report_path = (home / "r.json").string();
  const auto r = run("eval --subset daily_necessities --methods minz --sequences 3 --sequence-length 40 --seed 5 --safety hard --rules '" +
                     (home / "rules.json").string() + "' --out '" + report_path + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("set aside"), std::string::npos) << r.out;
  const json report = json::parse(test::read_file(report_path));
  EXPECT_EQ(report["config"]["safety"], "hard");
  EXPECT_EQ(report["config"]["rules"]["avoid"].size(), 5u);
  const json& minz = report["methods"]["minz"];
  EXPECT_EQ(minz["avoidance_accuracy"], 1.0);
  EXPECT_TRUE(minz["set_aside"].is_number());
  for (const auto& row : minz["sequences"]) {
    EXPECT_EQ(row["set_aside"], row["set_aside_ids"].size());
    EXPECT_LE(row["objects_packed"].get<int>() + row["set_aside"].get<int>(), 40);
  }
  const auto bad = [&](const std::string& name, const std::string& text) {
    test::write_file(home / name, text);
    return run("eval --methods minz --sequences 1 --rules '" + (home / name).string() + "' --out '" + (home / "never.json").string() + "'");
  };
  const std::string head = R"({"format": "opapack-rules", "version": 1, )";
  expect_one_line_error(bad("p.json", head + R"("avoid": [{"a": {"property": "squishy"}, "b": {"property": "edible"}}]})"), 3,
                        "p.json: field 'avoid[0].a.property': unknown property 'squishy'");
  expect_one_line_error(bad("m.json", head + R"("avoid": [{"a": {"property": "soft"}}]})"), 3, "m.json: field 'avoid[0]': a pair is");
  expect_one_line_error(bad("n.json", head + R"("max_fragile_load_kg": -2.5})"), 3,
                        "n.json: field 'max_fragile_load_kg' must be a number >= 0 (kg), not -2.5");
  EXPECT_FALSE(std::filesystem::exists(home / "never.json"));
  expect_one_line_error(run("eval --methods minz --sequences 1 --safety soft"), 2, "unknown safety mode 'soft' (known: none, hard)");
  expect_one_line_error(run("eval --methods minz --sequences 1 --safety hard --lookahead-depth 9"), 2, "lookahead depth 9 must be in 1..4");
}

TEST_F(Cli, ImportedCatalogIsUsableAndNotOverwrittenWithoutForce) {
  geometry::save_obj(test::box_mesh({0.05, 0.04, 0.03}), home / "m" / "box.obj");
  test::write_file(home / "p.csv", std::string(kHeader) + "tea,box of tea,box,kitchen,box.obj,0,0,0,1,0,1,0,0,0,cardboard,paper\n");
  const std::string out = (home / "mine.json").string();
  const std::string import = "catalog import --dir '" + (home / "m").string() + "' --properties '" + (home / "p.csv").string() + "' --out '" + out + "'";
  ASSERT_EQ(run(import).exit_code, 0);
  const std::string before = test::read_file(out);
  expect_one_line_error(run(import), 2, "exists; pass --force to replace it");
  EXPECT_EQ(test::read_file(out), before);
  EXPECT_EQ(run(import + " --force").exit_code, 0);
  const auto show = run("catalog show tea --json --catalog '" + out + "'");
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_EQ(json::parse(show.out)["properties"]["edible"], true);
  // Writing the report over an input is refused.
  expect_one_line_error(run("pack --catalog '" + out + "' --out '" + out + "'"), 2, "is also an input");
  EXPECT_EQ(test::read_file(out), test::read_file(out));
}

TEST_F(Cli, ImportWithoutAPropertyFileLabelsMeshesWithTheRecogniser) {
  geometry::save_obj(test::box_mesh({0.1, 0.07, 0.25}), home / "meshes" / "bottle_of_bleach.obj");
  geometry::save_obj(test::box_mesh({0.03, 0.02, 0.3}), home / "meshes" / "chef_knife.obj");
  const std::string out = (home / "mine.json").string();
  expect_one_line_error(run("catalog import --dir '" + (home / "meshes").string() + "' --out '" + out + "'"), 2, "needs --subset");
  const auto r = run("catalog import --dir '" + (home / "meshes").string() + "' --subset daily_necessities --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string labels = test::read_file(home / "mine.labels.csv");
  EXPECT_NE(labels.find("bottle_of_bleach,bottle of bleach,bleach,daily_necessities,bottle_of_bleach.obj,0,0,0,2,0,0,1,0,0"), std::string::npos) << labels;
  const auto show = run("catalog show chef_knife --json --catalog '" + out + "'");
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_EQ(json::parse(show.out)["properties"]["sharp"], true);
}

TEST_F(Cli, UnwritableOutputExitsFour) {
  test::write_file(home / "file", "x");
  expect_one_line_error(run("pack --out '" + (home / "file" / "r.json").string() + "'"), 4, "cannot create folder");
}

TEST_F(Cli, CatalogListShowStatsExport) {
  const auto stats = run("catalog stats --json");
  ASSERT_EQ(stats.exit_code, 0);
  const json s = json::parse(stats.out);
  EXPECT_GE(s["subsets"]["kitchen"]["objects"].get<int>(), 12);
  EXPECT_TRUE(s["subsets"]["kitchen"]["property_rates"]["fragile"].is_number());
  EXPECT_TRUE(s["subsets"]["daily_necessities"]["sequences_with_avoidance_pair"].is_number());
  const auto list = run("catalog list --subset kitchen --json");
  ASSERT_EQ(list.exit_code, 0);
  EXPECT_EQ(json::parse(list.out).size(), s["subsets"]["kitchen"]["objects"].get<std::size_t>());
  const auto show = run("catalog show kitchen_knife_01");
  EXPECT_EQ(show.exit_code, 0);
  EXPECT_NE(show.out.find("sharp=true"), std::string::npos);
  ASSERT_EQ(run("catalog export --id mug_01 --format obj --out '" + (home / "mug.obj").string() + "'").exit_code, 0);
  EXPECT_GT(geometry::load_mesh(home / "mug.obj").faces.size(), 20u);
  ASSERT_EQ(run("catalog export --id mug_01 --format glb --out '" + (home / "mug.glb").string() + "'").exit_code, 0);
  EXPECT_EQ(geometry::load_mesh(home / "mug.glb").faces.size(), geometry::load_mesh(home / "mug.obj").faces.size());
  EXPECT_EQ(run("catalog export --id mug_01 --format stl --out x.stl").exit_code, 2);
}

TEST_F(Cli, YcbImportMakesTheYcbSubsetAvailable) {
  const auto dir = test::ycb_dir();
  if (dir.empty()) GTEST_SKIP() << "YCB meshes not found";
  const auto r = run("catalog import --ycb '" + dir.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("imported 78 objects"), std::string::npos);
  const auto pack = run("pack --subset ycb --method dbl --seed 1 --sequence-length 30");
  EXPECT_EQ(pack.exit_code, 0) << pack.err;
  EXPECT_NE(pack.out.find("dbl on ycb"), std::string::npos);
}

// Ids become folder names: a path in an id, an id that differs from another only in case, and
// an id a built-in object has are refused with the row named, and nothing is written.
TEST_F(Cli, ImportRefusesIdsThatAreNotPortableOrAlreadyTaken) {
  geometry::save_obj(test::box_mesh({0.05, 0.04, 0.03}), home / "m" / "box.obj");
  const std::string out = (home / "mine.json").string();
  const auto import_row = [&](const std::string& id) {
    test::write_file(home / "p.csv", std::string(kHeader) + id + ",box,box,kitchen,box.obj,0,0,0,1,0,0,0,0,0,cardboard,air\n");
    return run("catalog import --dir '" + (home / "m").string() + "' --properties '" + (home / "p.csv").string() + "' --out '" + out + "'");
  };
  expect_one_line_error(import_row("../../x"), 3, "p.csv:2: column 'id': object id '../../x' must start with a letter or a digit");
  expect_one_line_error(import_row("a/b"), 3, "object id 'a/b' holds '/'");
  expect_one_line_error(import_row("/tmp/x"), 3, "object id '/tmp/x' must start with a letter or a digit");
  expect_one_line_error(import_row("./a"), 3, "object id './a' must start");
  expect_one_line_error(import_row("mug_01"), 3, "object id 'mug_01' is already taken by a built-in object");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(home / "x"));
  test::write_file(home / "p.csv", std::string(kHeader) + "Tea,box,box,kitchen,box.obj,0,0,0,1,0,0,0,0,0,cardboard,air\n" +
                                       "tea,box,box,kitchen,box.obj,0,0,0,1,0,0,0,0,0,cardboard,air\n");
  expect_one_line_error(run("catalog import --dir '" + (home / "m").string() + "' --properties '" + (home / "p.csv").string() + "' --out '" + out + "'"),
                        3, "object id 'tea' differs only in case from 'Tea'");
  // Every later command still works: nothing broken was left in the data home.
  EXPECT_EQ(run("catalog list --subset kitchen").exit_code, 0);
}

// Imported objects may form a subset of their own, which every command then takes by name.
TEST_F(Cli, AnImportedSubsetOfItsOwnIsPackedByName) {
  geometry::save_obj(test::box_mesh({0.05, 0.04, 0.03}), home / "m" / "box.obj");
  test::write_file(home / "p.csv", std::string(kHeader) + "tin,tin of paint,tin,garage,box.obj,0,0,0,4,0,0,1,0,0,steel,paint\n" +
                                       "rag,oily rag,rag,garage,box.obj,1,0,0,1,0,0,0,0,1,cotton,air\n");
  ASSERT_EQ(run("catalog import --dir '" + (home / "m").string() + "' --properties '" + (home / "p.csv").string() + "'").exit_code, 0);
  const auto pack = run("pack --subset garage --method hm --sequence-length 8 --seed 2");
  ASSERT_EQ(pack.exit_code, 0) << pack.err;
  EXPECT_NE(pack.out.find("hm on garage"), std::string::npos) << pack.out;
  expect_one_line_error(run("pack --subset attic"), 2, "unknown or empty subset 'attic'");
}

// The data home is no exception: a second import there is refused without --force, and one
// whose ids another imported catalog already has is refused with --force too.
TEST_F(Cli, ASecondImportIntoTheDataHomeNeedsForceAndKeepsIdsUnique) {
  geometry::save_obj(test::box_mesh({0.05, 0.04, 0.03}), home / "m" / "box.obj");
  test::write_file(home / "p.csv", std::string(kHeader) + "tea,box of tea,box,kitchen,box.obj,0,0,0,1,0,1,0,0,0,cardboard,paper\n");
  const std::string import = "catalog import --dir '" + (home / "m").string() + "' --properties '" + (home / "p.csv").string() + "'";
  ASSERT_EQ(run(import).exit_code, 0);
  const auto catalog_file = home / "catalogs" / "imported.json";
  const std::string before = test::read_file(catalog_file);
  expect_one_line_error(run(import), 2, "exists; pass --force to replace it");
  EXPECT_EQ(test::read_file(catalog_file), before);
  // Replacing it writes the meshes to a folder of their own and removes the old one after.
  ASSERT_EQ(run(import + " --force").exit_code, 0);
  const json replaced = json::parse(test::read_file(catalog_file));
  const std::string mesh = replaced["objects"][0]["mesh"];
  EXPECT_EQ(mesh.rfind("imported_meshes_2/", 0), 0u) << mesh;
  EXPECT_FALSE(std::filesystem::exists(home / "catalogs" / "imported_meshes"));
  EXPECT_TRUE(std::filesystem::exists(home / "catalogs" / mesh));
  // The same ids under another name in the data home would make every later command fail.
  expect_one_line_error(run(import + " --out '" + (home / "catalogs" / "again.json").string() + "'"), 3,
                        "object id 'tea' is already taken by the imported catalog");
  const auto show = run("catalog show tea --json");
  ASSERT_EQ(show.exit_code, 0) << show.err;
}

// Outputs follow symbolic links; counts and seeds are whole numbers; a learned method refuses a
// container of another grid, and a model of another method, naming both.
TEST_F(Cli, HostileArgumentsEndWithTheDocumentedBehaviour) {
  std::filesystem::create_directories(home / "real");
  test::write_file(home / "real" / "r.json", "{}");
  std::filesystem::create_symlink(home / "real" / "r.json", home / "link.json");
  ASSERT_EQ(run("pack --subset kitchen --method hm --sequence-length 10 --out '" + (home / "link.json").string() + "'").exit_code, 0);
  EXPECT_TRUE(std::filesystem::is_symlink(std::filesystem::symlink_status(home / "link.json")));
  EXPECT_EQ(json::parse(test::read_file(home / "real" / "r.json"))["method"], "hm");
  // `-` is standard output; the status lines then go to stderr, so the stream stays one file.
  const auto piped = run("pack --subset kitchen --method hm --sequence-length 6 --out -");
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(json::parse(piped.out)["method"], "hm");
  EXPECT_NE(piped.err.find("hm on kitchen"), std::string::npos) << piped.err;
  test::write_file(home / "names.csv", "name,length_cm,width_cm,height_cm\nceramic mug,12,8,10\n");
  const auto labels = run("recognize --in '" + (home / "names.csv").string() + "' --out -");
  ASSERT_EQ(labels.exit_code, 0) << labels.err;
  EXPECT_EQ(labels.out.rfind("name,soft,sharp,fragile", 0), 0u) << labels.out;
  EXPECT_NE(labels.out.find("\nceramic mug,0,0,1"), std::string::npos) << labels.out;
  expect_one_line_error(run("eval --sequences -1"), 2, "--sequences: '-1' is not a whole number");
  expect_one_line_error(run("pack --seed -1"), 2, "--seed: '-1' is not a whole number");
  expect_one_line_error(run("pack --seed 18446744073709551616"), 2, "is not a whole number in 0..18446744073709551615");
  expect_one_line_error(run("pack --method opa --container-cm 20,20,30 --sequence-length 5"), 2,
                        "was trained on a 32 x 32 cell grid (32.0 x 32.0 cm at 1.0 cm cells); this run's container is 20 x 20 cells");
  std::filesystem::create_directories(home / "models" / "opa");
  std::filesystem::copy_file(std::filesystem::path(OPAPACK_SOURCE_DIR) / "models" / "irbpp" / "model.pt", home / "models" / "opa" / "model.pt");
  expect_one_line_error(run("pack --method opa --sequence-length 5 --models '" + (home / "models").string() + "'"), 3,
                        "holds a model of method 'irbpp', not 'opa'");
  // Under a name of its own, any model loads.
  EXPECT_EQ(run("pack --method mine=" + (home / "models" / "opa" / "model.pt").string() + " --sequence-length 5").exit_code, 0);
}

// A distributed eval whose rank 1 is killed: rank 0 stops with one line naming rank 1 (it never
// joined, or its heartbeats stopped, depending on when the kill lands) and writes no report.
TEST_F(Cli, DistributedEvalStopsWithOneLineNamingAKilledRank) {
  const std::string job = "eval --sequences 2000 --workers 1 --dist-world 2 --dist-timeout 5 --dist-master 127.0.0.1:" +
                          std::to_string(test::free_tcp_port());
  const auto pid_file = home / "rank1.pid";
  const std::string start_rank_one = "OPAPACK_HOME='" + home.path().string() + "' '" OPAPACK_BINARY "' " + job +
                                     " --dist-rank 1 > /dev/null 2>&1 < /dev/null & echo $! > '" + pid_file.string() + "'";
  ASSERT_EQ(std::system(start_rank_one.c_str()), 0);
  std::thread killer([&] {
    std::this_thread::sleep_for(std::chrono::seconds(8));
    kill(static_cast<pid_t>(std::stol(test::read_file(pid_file))), SIGKILL);
  });
  const auto start = std::chrono::steady_clock::now();
  const auto r = run(job + " --dist-rank 0 --out '" + (home / "report.json").string() + "'");
  killer.join();
  expect_one_line_error(r, 5, "rank");
  EXPECT_NE(r.err.find(" 1 "), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(60));
  EXPECT_FALSE(std::filesystem::exists(home / "report.json"));
}

// The master's port is held by another program: rank 0 stops at once with one line naming the
// port and the reason, without c10d's own log lines.
TEST_F(Cli, DistributedEvalOnATakenPortIsOneLineNamingThePort) {
  const test::ListeningTcpPort taken;
  ASSERT_NE(taken.port(), 0);
  const std::string port = std::to_string(taken.port());
  const auto r = run("eval --sequences 2 --dist-world 2 --dist-rank 0 --dist-timeout 5 --dist-master 127.0.0.1:" + port);
  expect_one_line_error(r, 5, "could not listen on port " + port + " (Address already in use)");
}

}  // namespace
}  // namespace opapack
