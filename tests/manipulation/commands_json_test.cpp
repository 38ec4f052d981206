// JSON in and out of robot-level parameters and commands (kpo/io/commands_json.hpp), and the
// recording backend's JSON lines: round trips, the documented form, named errors.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kpo/io/commands_json.hpp"
#include "kpo/robot/recording_backend.hpp"
#include "manipulation_fixtures.hpp"

TEST_CASE("commands JSON: round trip of an under-crossing and the documented form",
          "[manipulation][json]") {
  const kpo::test::rendered_state st = kpo::test::random_state(8, 1);
  const kpo::centreline_heights ch{st.rope.centreline.points};
  const kpo::cross_parameters c = kpo::test::end_cross(0.4, 0.25, -70, kpo::level::lower);
  const kpo::robot_parameters r = kpo::robot_parameters_of(c, st.rope.truth_kdata, ch);
  const auto cmds = kpo::cross_commands(r, st.rope.truth_kdata, ch);
  const nlohmann::ordered_json j = kpo::commands_to_json(cmds);
  CHECK(j[0].dump().rfind("{\"arm\":\"helper\",\"cmd\":\"grasp_rope\",\"x\":", 0) == 0);
  CHECK(j[1].dump() == "{\"arm\":\"helper\",\"cmd\":\"lift_rope\",\"dz\":0.1}");
  CHECK(j.back().dump() == "{\"arm\":\"helper\",\"cmd\":\"release_rope\"}");
  // through text, exactly (doubles print round-trippably)
  const auto back = kpo::commands_from_json(nlohmann::json::parse(j.dump()));
  CHECK(back == cmds);
  const nlohmann::ordered_json pj = kpo::parameters_to_json(r);
  CHECK(pj["via"].size() == r.via.size());
  const kpo::robot_parameters rb = kpo::parameters_from_json(nlohmann::json::parse(pj.dump()));
  CHECK(rb.grasp == r.grasp);
  CHECK(rb.cross == r.cross);
  CHECK(rb.destination == r.destination);
  CHECK(rb.via == r.via);
  CHECK(rb.path == r.path);
}

TEST_CASE("commands JSON: malformed input names the element and field", "[manipulation][json]") {
  using nlohmann::json;
  CHECK_THROWS_WITH(kpo::commands_from_json(json::parse(R"({"arm":"main"})")),
                    Catch::Contains("commands: expected an array"));
  CHECK_THROWS_WITH(kpo::commands_from_json(json::parse(R"([{"arm":"main","cmd":"release_rope"},{"cmd":"lift_rope","dz":0.1}])")),
                    Catch::Contains("commands[1]: field \"arm\" is missing"));
  CHECK_THROWS_WITH(kpo::commands_from_json(json::parse(R"([{"arm":"left","cmd":"release_rope"}])")),
                    Catch::Contains("commands[0] field \"arm\": arm 'left'"));
  CHECK_THROWS_WITH(kpo::commands_from_json(json::parse(R"([{"arm":"main","cmd":"tie_knot"}])")),
                    Catch::Contains("unknown command \"tie_knot\""));
  CHECK_THROWS_WITH(kpo::commands_from_json(json::parse(R"([{"arm":"main","cmd":"move_rope","x":1,"y":0,"z":"up","theta":0}])")),
                    Catch::Contains("commands[0] field \"z\": expected a number"));
  CHECK_THROWS_WITH(kpo::commands_from_json(json::parse(R"([{"arm":"main","cmd":"lift_rope","dz":-1}])")),
                    Catch::Contains("command 1 (lift_rope): dz = -1"));
  CHECK_THROWS_AS(kpo::parameters_from_json(json::parse(R"({"grasp":{"x":0,"y":0,"z":0,"theta":0}})")),
                  kpo::invalid_command);
}

TEST_CASE("recording backend: JSON lines of a planned motion, rejections", "[manipulation][json]") {
  const kpo::workcell cell = kpo::default_workcell();
  using kpo::arm_id;
  const std::vector<kpo::robot_command> cmds{
      kpo::grasp_rope{arm_id::main, {{0.6, 0.05, 0.004}, 0.5}}, kpo::lift_rope{arm_id::main, 0.1},
      kpo::move_rope{arm_id::main, {{0.65, -0.05, 0.104}, 1.0}},
      kpo::move_rope{arm_id::main, {{0.68, -0.08, 0.004}, 1.0}}, kpo::release_rope{arm_id::main}};
  const kpo::step_motion m = kpo::plan_motion(cell, cmds, cell.main.home, cell.helper.home);
  REQUIRE(m.ok());
  std::ostringstream log;
  kpo::recording_backend main(log, "main", cell.main.home), helper(log, "helper", cell.helper.home);
  const kpo::execution_result e = kpo::execute_motion(m, main, helper);
  REQUIRE(e.ok);
  // replay the lines: every trajectory sample, in order, ends at the planned last joints
  std::istringstream in(log.str());
  std::string line;
  std::size_t samples = 0, headers = 0, grippers = 0, expected = 0;
  Eigen::VectorXd last;
  for (const auto& a : m.actions)
    if (const auto* t = std::get_if<kpo::joint_trajectory>(&a.what)) expected += t->q.size();
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line);
    CHECK(j["arm"] == "main");
    if (j.contains("q")) {
      ++samples;
      last = Eigen::VectorXd(static_cast<Eigen::Index>(j["q"].size()));
      for (std::size_t i = 0; i < j["q"].size(); ++i) last(static_cast<Eigen::Index>(i)) = j["q"][i];
    } else if (j["kind"] == "trajectory") {
      ++headers;
    } else {
      CHECK(j["kind"] == "gripper");
      ++grippers;
    }
  }
  CHECK(samples == expected);
  CHECK(grippers == 2);
  CHECK(headers == 3);  // to the grasp, the carry, the retreat
  CHECK((last - main.joints()).norm() == 0.0);
  CHECK(main.joints() == std::get<kpo::joint_trajectory>(m.actions.back().what).q.back());

  // a trajectory that does not start at the present joints is rejected, nothing written
  std::ostringstream log2;
  kpo::recording_backend b(log2, "main", cell.main.home);
  kpo::joint_trajectory t;
  t.q = {cell.main.home + Eigen::VectorXd::Constant(7, 0.1), cell.main.home};
  t.time = {0.0, 1.0};
  const kpo::motion_result r = b.execute(t);
  CHECK(r.status == kpo::motion_status::rejected);
  CHECK_THAT(r.message, Catch::Contains("starts 0.1") && Catch::Contains("away from the present joints"));
  CHECK(log2.str().empty());
  t.q = {cell.main.home, cell.main.home};
  t.time = {0.0};
  CHECK_THAT(b.execute(t).message, Catch::Contains("2 samples but 1 times"));
  t.time = {0.0, -1.0};
  CHECK_THAT(b.execute(t).message, Catch::Contains("time decreases at sample 1"));
  t.q = {cell.main.home, Eigen::VectorXd::Zero(6)};
  t.time = {0.0, 1.0};
  CHECK_THAT(b.execute(t).message, Catch::Contains("sample 1 has 6 joints, the arm 7"));
  CHECK_THROWS_AS(kpo::recording_backend(log2, "x", Eigen::VectorXd()), kpo::invalid_kinematics);
}
