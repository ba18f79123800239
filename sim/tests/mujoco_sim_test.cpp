// Tests of kme_sim on the bundled Nao (nao-academics: the 26 joints in NAOqi "Body" order, model
// data/models/nao.xml) and on the test arm of the body layer.
#include <kme/sim/mujoco_sim.hpp>
#include <kme/body/import.hpp>

#include <gtest/gtest.h>
#include <sstream>
#include <fstream>
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>


namespace {

using kme::sim::MujocoSim;

kme::RobotDescription robot(const std::string& path = std::string(KME_DATA_DIR) + "/robots/nao-academics.robot.xml") {
    auto loaded = kme::load_robot_file(path);
    EXPECT_TRUE(loaded.robot) << loaded.diagnostics.to_string();
    return loaded.robot ? *loaded.robot : kme::RobotDescription{};
}

std::unique_ptr<MujocoSim> load_model() {
    std::string error;
    auto sim = MujocoSim::load(robot(), &error);
    EXPECT_NE(sim, nullptr) << error;
    return sim;
}

double foot_sum(const MujocoSim& sim) {
    double s = 0;
    for (double f : sim.foot_pressures()) s += f;
    return s;
}

int joint(const MujocoSim& sim, const char* name) {
    const int j = sim.index_of(name);
    EXPECT_GE(j, 0) << name;
    return j;
}

TEST(NaoSim, LoadsWithNaoqiJointsInBodyOrder) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const std::vector<std::string> expected = {
        "HeadYaw",        "HeadPitch",     "LShoulderPitch", "LShoulderRoll", "LElbowYaw",
        "LElbowRoll",     "LWristYaw",     "LHand",          "LHipYawPitch",  "LHipRoll",
        "LHipPitch",      "LKneePitch",    "LAnklePitch",    "LAnkleRoll",    "RHipYawPitch",
        "RHipRoll",       "RHipPitch",     "RKneePitch",     "RAnklePitch",   "RAnkleRoll",
        "RShoulderPitch", "RShoulderRoll", "RElbowYaw",      "RElbowRoll",    "RWristYaw",
        "RHand"};
    ASSERT_EQ(sim->joint_count(), 26);
    EXPECT_EQ(sim->joint_names(), expected);
    for (int i = 0; i < 26; ++i) EXPECT_EQ(sim->index_of(expected[i]), i);
    EXPECT_EQ(sim->index_of("NoSuchJoint"), -1);
    EXPECT_NEAR(sim->total_mass(), 5.3054, 0.001);
}

TEST(NaoSim, ActuatorLimitsAreTheDocumentedEfforts) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    struct E { const char* side_free; double effort; };
    // facts sheet "Limits, speeds, torques", effort column (N m); same for both sides
    const std::array<E, 14> efforts = {{{"HeadYaw", 1.547},     {"HeadPitch", 1.532},
                                        {"ShoulderPitch", 1.329}, {"ShoulderRoll", 1.7835},
                                        {"ElbowYaw", 1.547},    {"ElbowRoll", 1.532},
                                        {"WristYaw", 0.4075},   {"Hand", 0.292},
                                        {"HipYawPitch", 3.348}, {"HipRoll", 3.348},
                                        {"HipPitch", 3.023},    {"KneePitch", 3.023},
                                        {"AnklePitch", 3.023},  {"AnkleRoll", 3.348}}};
    int checked = 0;
    for (const auto& e : efforts) {
        const std::string base = e.side_free;
        const bool head = base.rfind("Head", 0) == 0;
        for (const std::string& name : head ? std::vector<std::string>{base}
                                           : std::vector<std::string>{"L" + base, "R" + base}) {
            const int j = sim->index_of(name);
            ASSERT_GE(j, 0) << name;
            EXPECT_DOUBLE_EQ(sim->effort_limit(j), e.effort) << name;
            ++checked;
        }
    }
    EXPECT_EQ(checked, 26);
    // a few ranges from the same table
    EXPECT_DOUBLE_EQ(sim->joint_min(joint(*sim, "LShoulderRoll")), -0.314159);
    EXPECT_DOUBLE_EQ(sim->joint_max(joint(*sim, "RShoulderRoll")), 0.314159);
    EXPECT_DOUBLE_EQ(sim->joint_max(joint(*sim, "RAnklePitch")), 0.932006);
    EXPECT_DOUBLE_EQ(sim->joint_max(joint(*sim, "LHand")), 1.0);
}

TEST(NaoSim, StandsTenSecondsInRestPose) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const double h0 = sim->torso_height();
    EXPECT_GT(h0, 0.25);
    EXPECT_LT(h0, 0.36);
    sim->step(10.0);
    EXPECT_NEAR(sim->time(), 10.0, 1e-6);
    EXPECT_FALSE(sim->fallen());
    EXPECT_NEAR(sim->torso_height(), h0, 0.03);
    const auto a = sim->torso_angles();
    EXPECT_LT(std::fabs(a[0]), 0.1);
    EXPECT_LT(std::fabs(a[1]), 0.2);
    const double weight = sim->total_mass() * 9.81;
    EXPECT_NEAR(foot_sum(*sim), weight, 0.15 * weight);
    // both feet carry load, and the IMU sees gravity only
    const auto f = sim->foot_pressures();
    EXPECT_GT(f[0] + f[1] + f[2] + f[3], 0.25 * weight);
    EXPECT_GT(f[4] + f[5] + f[6] + f[7], 0.25 * weight);
    const auto acc = sim->accelerometer();
    EXPECT_NEAR(std::sqrt(acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]), 9.81, 0.3);
    for (double w : sim->gyroscope()) EXPECT_LT(std::fabs(w), 0.05);
}

TEST(NaoSim, CollapsesWithoutStiffness) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const double h0 = sim->torso_height();
    sim->set_all_stiffness(0.0);
    for (int j = 0; j < sim->joint_count(); ++j) EXPECT_EQ(sim->stiffness(j), 0.0);
    sim->step(3.0);
    EXPECT_TRUE(h0 - sim->torso_height() > 0.10 || sim->fallen())
        << "height " << sim->torso_height() << " (start " << h0 << ")";
}

TEST(NaoSim, ServoReachesANewTargetWithinOneSecond) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    std::vector<double> targets(sim->rest_pose().begin(), sim->rest_pose().end());
    const int j = joint(*sim, "LShoulderPitch");
    targets[j] = 0.3;  // arm from hanging to nearly horizontal
    sim->set_targets(targets.data());
    sim->step(1.0);
    EXPECT_NEAR(sim->positions()[j], 0.3, 0.05);
    EXPECT_FALSE(sim->fallen());

    const int hy = joint(*sim, "HeadYaw");
    sim->set_target(hy, 1.0);
    sim->step(1.0);
    EXPECT_NEAR(sim->positions()[hy], 1.0, 0.05);
}

TEST(NaoSim, SquatsUnderLoad) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const double h0 = sim->torso_height();
    std::vector<double> targets(sim->rest_pose().begin(), sim->rest_pose().end());
    for (const char* side : {"L", "R"}) {
        targets[joint(*sim, (std::string(side) + "HipPitch").c_str())] = -0.7;
        targets[joint(*sim, (std::string(side) + "KneePitch").c_str())] = 1.4;
        targets[joint(*sim, (std::string(side) + "AnklePitch").c_str())] = -0.7;
    }
    sim->set_targets(targets.data());
    sim->step(2.0);
    EXPECT_FALSE(sim->fallen());
    const int k = joint(*sim, "RKneePitch");
    EXPECT_NEAR(sim->positions()[k], 1.4, 0.05);
    EXPECT_LT(sim->torso_height(), h0 - 0.02);  // it went down
    const double weight = sim->total_mass() * 9.81;
    double sum = 0;
    for (double f : sim->foot_pressures()) sum += f;
    EXPECT_NEAR(sum, weight, 0.15 * weight);
}

TEST(NaoSim, TargetsAreClampedAndHipYawPitchIsCoupled) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const int j = joint(*sim, "LElbowRoll");
    sim->set_target(j, 0.5);  // beyond the upper limit -0.0349066
    EXPECT_DOUBLE_EQ(sim->target(j), sim->joint_max(j));
    const int l = joint(*sim, "LHipYawPitch"), r = joint(*sim, "RHipYawPitch");
    sim->set_target(l, -0.3);
    EXPECT_DOUBLE_EQ(sim->target(r), -0.3);
    sim->set_target(r, 0.2);  // ignored: the left joint drives the shared motor
    EXPECT_DOUBLE_EQ(sim->target(r), -0.3);
    sim->step(1.0);
    EXPECT_NEAR(sim->positions()[l], -0.3, 0.05);
    EXPECT_NEAR(sim->positions()[r], sim->positions()[l], 0.01);
    sim->set_stiffness(l, 0.4);
    EXPECT_DOUBLE_EQ(sim->stiffness(r), 0.4);
}

TEST(NaoSim, HandMovesALimpArmAndAStiffServoResists) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const char* chain[] = {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw", "LHand"};
    const int j = joint(*sim, "LShoulderPitch");
    const double rest = sim->positions()[j];
    const double goal = 0.4;  // lift the arm forward by about 1 rad

    // stiffness on: the servo holds its target against the hand
    sim->set_external_hold(j, goal, 1.0);
    EXPECT_TRUE(sim->has_external_hold(j));
    sim->step(2.0);
    EXPECT_NEAR(sim->positions()[j], rest, 0.1);
    EXPECT_FALSE(sim->fallen());

    // chain limp: the hand moves the arm
    for (const char* name : chain) sim->set_stiffness(joint(*sim, name), 0.0);
    sim->step(2.0);
    EXPECT_NEAR(sim->positions()[j], goal, 0.1);
    EXPECT_FALSE(sim->fallen());

    // released: the limp arm falls back down under gravity
    sim->clear_external_hold(j);
    EXPECT_FALSE(sim->has_external_hold(j));
    sim->step(2.0);
    EXPECT_GT(sim->positions()[j], goal + 0.5);
}

TEST(NaoSim, ViewerKeyframeMatchesTheRestState) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const mjModel* m = sim->model();
    const mjData* d = sim->data();
    const int key = mj_name2id(m, mjOBJ_KEY, "rest");
    ASSERT_GE(key, 0);
    for (int i = 0; i < m->nq; ++i) EXPECT_NEAR(m->key_qpos[key * m->nq + i], d->qpos[i], 1e-5) << "qpos " << i;
    for (int i = 0; i < m->nu; ++i) EXPECT_NEAR(m->key_ctrl[key * m->nu + i], d->ctrl[i], 1e-9) << "ctrl " << i;
}

TEST(NaoSim, BadPathGivesNullAndAMessageWithThePath) {
    std::string error;
    const std::string path = "/nonexistent/dir/no_such_nao.xml";
    auto r = robot();
    r.model_file = path;
    auto sim = MujocoSim::load(r, &error);
    EXPECT_EQ(sim, nullptr);
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_EQ(MujocoSim::load(r, nullptr), nullptr);  // error pointer optional
}

TEST(NaoSim, TwentyTwoJointRobotHoldsTheOthersAtRest) {
    std::string error;
    auto sim = MujocoSim::load(robot(std::string(KME_DATA_DIR) + "/robots/nao-rc.robot.xml"), &error);
    ASSERT_TRUE(sim) << error;
    EXPECT_EQ(sim->joint_count(), 22);
    EXPECT_EQ(sim->index_of("LHand"), -1);
    // the wrists and hands the description lacks are servoed at the model's rest keyframe
    const mjModel* m = sim->model();
    const int wrist = mj_name2id(m, mjOBJ_JOINT, "LWristYaw");
    sim->step(2.0);
    EXPECT_NEAR(sim->data()->qpos[m->jnt_qposadr[wrist]], 0.0, 0.02);
    EXPECT_FALSE(sim->fallen());
}

TEST(NaoSim, OneHipMotorOfNaoV6DrivesBothHips) {
    // nao-v6 has one LHipYawPitch (LoLA's); the model's RHipYawPitch is tied to it by an equality
    std::string error;
    auto sim = MujocoSim::load(robot(std::string(KME_DATA_DIR) + "/robots/nao-v6.robot.xml"), &error);
    ASSERT_TRUE(sim) << error;
    ASSERT_EQ(sim->joint_count(), 25);
    EXPECT_EQ(sim->index_of("RHipYawPitch"), -1);
    sim->set_target(sim->index_of("LHipYawPitch"), -0.3);
    sim->step(1.0);
    const mjModel* m = sim->model();
    const double right = sim->data()->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "RHipYawPitch")]];
    EXPECT_NEAR(sim->positions()[sim->index_of("LHipYawPitch")], -0.3, 0.05);
    EXPECT_NEAR(right, sim->positions()[sim->index_of("LHipYawPitch")], 0.01);
    EXPECT_FALSE(sim->fallen());
}

TEST(NaoSim, SensorsAreNamedForTheServer) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const std::vector<std::string> expected = {"accel.x",  "accel.y",  "accel.z",  "gyro.x",   "gyro.y",   "gyro.z",
                                               "angle.x",  "angle.y",  "fsr.l.fl", "fsr.l.fr", "fsr.l.rl", "fsr.l.rr",
                                               "fsr.r.fl", "fsr.r.fr", "fsr.r.rl", "fsr.r.rr", "sim.torso_height",
                                               "sim.fallen"};
    EXPECT_EQ(sim->sensor_names(), expected);
    sim->step(0.5);
    std::vector<double> values(expected.size());
    sim->read_sensors(values);
    EXPECT_NEAR(values[2], 9.81, 0.5);
    EXPECT_DOUBLE_EQ(values[16], sim->torso_height());
    EXPECT_EQ(values[17], 0.0);
    EXPECT_DOUBLE_EQ(values[8], sim->foot_pressures()[0]);
}

TEST(NaoSim, LaysFaceUpAndFaceDown) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const double standing = sim->torso_height();
    for (auto how : {MujocoSim::Lying::face_up, MujocoSim::Lying::face_down}) {
        sim->reset();
        const std::vector<double> before(sim->positions().begin(), sim->positions().end());
        sim->lay(how);
        EXPECT_TRUE(sim->fallen());
        for (std::size_t j = 0; j < before.size(); ++j) EXPECT_NEAR(sim->positions()[j], before[j], 1e-12);
        sim->step(2.0);
        // still lying, low, on its back (torso x axis up) or its front (down)
        EXPECT_TRUE(sim->fallen());
        EXPECT_LT(sim->torso_height(), 0.5 * standing);
        const mjtNum* xmat = sim->data()->xmat + 9 * sim->body().root_body();
        const double forward_up = xmat[6];  // world z component of the torso's x axis
        if (how == MujocoSim::Lying::face_up) EXPECT_GT(forward_up, 0.7);
        else EXPECT_LT(forward_up, -0.7);
    }
}

TEST(NaoSim, LaysOnEitherSideTiltedAndDropped) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    for (auto how : {MujocoSim::Lying::side_left, MujocoSim::Lying::side_right}) {
        sim->reset();
        sim->lay(how);
        EXPECT_TRUE(sim->fallen());
        // the left (y) axis points down on the left side, up on the right
        const double left_up = sim->torso_up_components()[1];
        if (how == MujocoSim::Lying::side_left) EXPECT_LT(left_up, -0.95);
        else EXPECT_GT(left_up, 0.95);
    }
    // a tilt about the world's x axis and a drop: higher above the floor at first, then it lands
    sim->reset();
    sim->lay(MujocoSim::Lying::face_up);
    const double flat = sim->torso_height();
    sim->reset();
    sim->lay(MujocoSim::Lying::face_up, 0.1, 0.0, 0.05);
    EXPECT_GT(sim->torso_height(), flat + 0.03);
    sim->step(1.5);
    EXPECT_LT(sim->torso_height(), flat + 0.03);
}

TEST(NaoSim, AModelTimestepThePhysicsCannotRunIsAnError) {
    // 0 froze the physics silently; 1e-7 s slowed the loop to 4 Hz
    auto r = robot();
    std::ifstream in(r.model_file);
    std::stringstream text;
    text << in.rdbuf();
    const std::string model = text.str();
    const auto at = model.find("timestep=\"0.002\"");
    ASSERT_NE(at, std::string::npos);
    std::string folder = (std::filesystem::temp_directory_path() / "kme-sim-XXXXXX").string();
    ASSERT_NE(mkdtemp(folder.data()), nullptr);
    for (const char* bad : {"0", "1e-7", "0.5"}) {
        std::string changed = model;
        changed.replace(at, std::string("timestep=\"0.002\"").size(), std::string("timestep=\"") + bad + "\"");
        const auto path = folder + "/nao.xml";
        std::ofstream(path) << changed;
        r.model_file = path;
        std::string error;
        EXPECT_EQ(MujocoSim::load(r, &error), nullptr) << bad;
        EXPECT_NE(error.find("the simulator takes 0.0001 .. 0.05 s"), std::string::npos) << error;
    }
    std::filesystem::remove_all(folder);
}

TEST(ArmSim, AFixedBaseArmServosItsJoints) {
    // the body layer's test arm has no actuators: the simulator says what is missing
    std::string error;
    auto r = robot(std::string(KME_SIM_TESTDATA) + "/arm.robot.xml");
    EXPECT_FALSE(MujocoSim::load(r, &error));
    EXPECT_NE(error.find("joint 'shoulder_yaw' has no force-limited <position> actuator"), std::string::npos) << error;
}

TEST(NaoSim, StepCarriesRemaindersAndResetRestores) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const double dt = sim->timestep();
    EXPECT_EQ(sim->step(0.6 * dt), 0);
    EXPECT_EQ(sim->step(0.6 * dt), 1);
    EXPECT_EQ(sim->step(0.012), static_cast<int>(std::lround(0.012 / dt)));
    EXPECT_EQ(sim->step(-1.0), 0);
    const double h0 = [&] { auto s = load_model(); return s->torso_height(); }();
    sim->set_all_stiffness(0.0);
    sim->step(1.0);
    sim->reset();
    EXPECT_DOUBLE_EQ(sim->time(), 0.0);
    EXPECT_DOUBLE_EQ(sim->torso_height(), h0);
    for (int j = 0; j < sim->joint_count(); ++j) {
        EXPECT_EQ(sim->stiffness(j), 1.0);
        EXPECT_DOUBLE_EQ(sim->positions()[j], sim->rest_pose()[j]);
    }
}

// a robot kme robot import wrote from a model of the body layer's tests, simulated
std::unique_ptr<MujocoSim> imported(const std::string& model, const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / ("kme_sim_import_" + name);
    kme::body::ImportOptions o;
    o.name = name;
    o.out_dir = dir.string();
    auto r = kme::body::import_robot(std::string(KME_SIM_TESTDATA) + "/" + model, o);
    EXPECT_TRUE(r.robot) << r.error;
    std::string error;
    auto sim = MujocoSim::load(robot(r.description_path), &error);
    EXPECT_TRUE(sim) << error;
    return sim;
}

TEST(ImportedSim, UrdfBipedStandsAndCollapsesWhenLimp) {
    auto sim = imported("biped.urdf", "biped");
    ASSERT_TRUE(sim);
    EXPECT_EQ(sim->joint_count(), 12);
    const double h0 = sim->torso_height();
    sim->step(3.0);
    EXPECT_FALSE(sim->fallen());
    EXPECT_NEAR(sim->torso_height(), h0, 0.02);
    for (int j = 0; j < sim->joint_count(); ++j) EXPECT_NEAR(sim->positions()[j], sim->rest_pose()[j], 0.05) << sim->joint_names()[j];
    // knees bent (a straight-legged robot balances on locked knees), then limp: it sinks
    std::vector<double> crouch(sim->rest_pose().begin(), sim->rest_pose().end());
    for (const char* side : {"l_", "r_"}) {
        crouch[joint(*sim, (std::string(side) + "hip_pitch").c_str())] = -0.4;
        crouch[joint(*sim, (std::string(side) + "knee").c_str())] = 0.8;
        crouch[joint(*sim, (std::string(side) + "ankle_pitch").c_str())] = -0.4;
    }
    sim->set_targets(crouch.data());
    sim->step(1.5);
    EXPECT_FALSE(sim->fallen());
    const double crouched = sim->torso_height();
    EXPECT_LT(crouched, h0 - 0.01);
    sim->set_all_stiffness(0.0);
    sim->step(3.0);
    EXPECT_TRUE(sim->fallen() || sim->torso_height() < crouched - 0.05) << sim->torso_height();
}

TEST(ImportedSim, ArmHoldsItsPoseAgainstGravity) {
    auto sim = imported("arm.xml", "arm");
    ASSERT_TRUE(sim);
    std::vector<double> targets(sim->rest_pose().begin(), sim->rest_pose().end());
    targets[1] = 0.8;  // the shoulder forward: gravity pulls on it
    sim->set_targets(targets.data());
    sim->step(2.0);
    EXPECT_NEAR(sim->positions()[1], 0.8, 0.05);
    EXPECT_FALSE(sim->fallen());  // a fixed base never falls
}

}  // namespace

TEST(NaoSim, ResetsStandingAtAPose) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const double standing = sim->torso_height();
    std::vector<double> squat(sim->rest_pose().begin(), sim->rest_pose().end());
    for (const char* n : {"LHipPitch", "RHipPitch", "LAnklePitch", "RAnklePitch"}) squat[joint(*sim, n)] = -0.8;
    for (const char* n : {"LKneePitch", "RKneePitch"}) squat[joint(*sim, n)] = 1.6;
    sim->reset(squat);
    for (std::size_t j = 0; j < squat.size(); ++j) {
        EXPECT_NEAR(sim->positions()[j], squat[j], 1e-9) << sim->joint_names()[j];
        EXPECT_NEAR(sim->target(static_cast<int>(j)), squat[j], 1e-9);
    }
    EXPECT_LT(sim->torso_height(), standing - 0.03);  // lower, on its soles
    sim->step(1.0);
    EXPECT_FALSE(sim->fallen());
    EXPECT_GT(foot_sum(*sim), 0.8 * sim->total_mass() * 9.81);
    EXPECT_NEAR(sim->positions()[joint(*sim, "LKneePitch")], 1.6, 0.05);
}

TEST(NaoSim, PerturbedServosAndMasses) {
    auto sim = load_model();
    ASSERT_TRUE(sim);
    const int knee = joint(*sim, "LKneePitch");
    const int a = [&] {
        for (int k = 0; k < sim->model()->nu; ++k)
            if (sim->model()->actuator_trnid[2 * k] == sim->body().joint(static_cast<std::size_t>(knee)).joint) return k;
        return -1;
    }();
    ASSERT_GE(a, 0);
    const double effort = sim->model()->actuator_forcerange[2 * a + 1];
    const double kp = sim->model()->actuator_gainprm[a * mjNGAIN];
    sim->perturb_servo(knee, 0.5, 2.0);
    EXPECT_NEAR(sim->model()->actuator_forcerange[2 * a + 1], 0.5 * effort, 1e-12);
    EXPECT_NEAR(sim->model()->actuator_gainprm[a * mjNGAIN], 0.5 * kp, 1e-12);
    sim->set_stiffness(knee, 0.5);  // stiffness scales the perturbed servo
    EXPECT_NEAR(sim->model()->actuator_forcerange[2 * a + 1], 0.25 * effort, 1e-12);
    sim->reset();  // the perturbation stays
    EXPECT_NEAR(sim->model()->actuator_forcerange[2 * a + 1], 0.5 * effort, 1e-12);
    // heavier torso: MuJoCo's derived numbers follow after model_changed()
    const int torso = sim->body().root_body();
    const double before = sim->model()->body_subtreemass[0];
    sim->mutable_model()->body_mass[torso] += 1.0;
    sim->model_changed();
    EXPECT_NEAR(sim->model()->body_subtreemass[0], before + 1.0, 1e-9);
    sim->step(0.5);
    EXPECT_FALSE(sim->fallen());
}

namespace {

// The ROBOTIS OP3 (data/models/op3.xml): 20 XM430-W350 servos in servo id order, the URDF's mass,
// standing on its soles at rest and lying when laid face down. Kept short (4.5 s of physics).
std::unique_ptr<MujocoSim> load_op3() {
    std::string error;
    auto sim = MujocoSim::load(robot(std::string(KME_DATA_DIR) + "/robots/op3.robot.xml"), &error);
    EXPECT_NE(sim, nullptr) << error;
    return sim;
}

TEST(Op3Sim, LoadsItsServosInIdOrderWithTheUrdfMass) {
    auto sim = load_op3();
    ASSERT_TRUE(sim);
    const std::vector<std::string> ids = {
        "r_sho_pitch", "l_sho_pitch", "r_sho_roll",  "l_sho_roll",  "r_el",       "l_el",        "r_hip_yaw",
        "l_hip_yaw",   "r_hip_roll",  "l_hip_roll",  "r_hip_pitch", "l_hip_pitch", "r_knee",     "l_knee",
        "r_ank_pitch", "l_ank_pitch", "r_ank_roll",  "l_ank_roll",  "head_pan",   "head_tilt"};
    EXPECT_EQ(sim->joint_names(), ids);
    for (int j = 0; j < sim->joint_count(); ++j) EXPECT_DOUBLE_EQ(sim->effort_limit(j), 4.1) << ids[static_cast<std::size_t>(j)];
    // robotis_op3.inertia.xacro: 21 links, 3.14747 kg
    EXPECT_NEAR(sim->total_mass(), 3.14747, 0.02 * 3.14747);
    EXPECT_TRUE(sim->has_imu());
    EXPECT_DOUBLE_EQ(sim->joint_max(joint(*sim, "r_hip_pitch")), 2.35619);
}

TEST(Op3Sim, StandsThreeSecondsInRestPoseAndLiesWhenLaidDown) {
    auto sim = load_op3();
    ASSERT_TRUE(sim);
    const double h0 = sim->torso_height();
    EXPECT_GT(h0, 0.2);
    EXPECT_LT(h0, 0.4);
    sim->step(3.0);
    EXPECT_FALSE(sim->fallen());
    EXPECT_NEAR(sim->torso_height(), h0, 0.02);
    const auto a = sim->torso_angles();
    EXPECT_LT(std::fabs(a[0]), 0.05);
    EXPECT_LT(std::fabs(a[1]), 0.05);
    const auto acc = sim->accelerometer();
    EXPECT_NEAR(std::sqrt(acc[0] * acc[0] + acc[1] * acc[1] + acc[2] * acc[2]), 9.81, 0.3);
    // standing on its soles: both sole boxes rest on the floor (centre at half their height)
    const mjModel* m = sim->model();
    const mjData* d = sim->data();
    for (const char* sole : {"l_sole", "r_sole"}) {
        const int g = mj_name2id(m, mjOBJ_GEOM, sole);
        ASSERT_GE(g, 0) << sole;
        EXPECT_NEAR(d->geom_xpos[3 * g + 2], 0.0075, 0.003) << sole;
    }
    sim->reset();
    sim->lay(MujocoSim::Lying::face_down);
    sim->step(1.5);
    EXPECT_TRUE(sim->fallen());
    EXPECT_LT(sim->torso_height(), 0.5 * h0);
    const mjtNum* xmat = sim->data()->xmat + 9 * sim->body().root_body();
    EXPECT_LT(xmat[6], -0.7);  // the trunk's x axis points down: on its front
}

}  // namespace
