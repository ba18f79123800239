// kme-sim-check - load a robot's MuJoCo model, simulate, print what a tuner wants to see.
//
//   kme-sim-check [ROBOT] [--seconds S] [--stiffness K] [--every S]
//
// ROBOT is a bundled robot name or a description file (default nao-academics).
// Starts in the rest pose with the given stiffness on every joint (default 1), runs S simulated
// seconds (default 10) as fast as possible and prints torso height, torso angles, the fallen flag
// and the foot forces every `--every` seconds (default 1), then a summary with the simulation
// speed. Exit status: 0 = still standing at the end, 1 = fallen, 2 = usage or load error.
#include <kme/sim/mujoco_sim.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>


namespace {

void usage() {
    std::fprintf(stderr, "usage: kme-sim-check [ROBOT] [--seconds S] [--stiffness K] [--every S]\n"
                         "ROBOT: a bundled robot name or a description file (default nao-academics)\n");
}

bool number_arg(int argc, char** argv, int& i, double& out) {
    if (i + 1 >= argc) return false;
    char* end = nullptr;
    out = std::strtod(argv[++i], &end);
    return end && *end == '\0';
}

void print_status(const kme::sim::MujocoSim& sim) {
    const auto f = sim.foot_pressures();
    double left = 0, right = 0;
    // the first half of the touch sensors are the left foot's (Nao: LoLA order)
    for (std::size_t i = 0; i < f.size(); ++i) (i < f.size() / 2 ? left : right) += f[i];
    const auto a = sim.torso_angles();
    std::printf("t=%6.2f s  height=%.4f m  roll=%+.3f pitch=%+.3f rad  fallen=%s  feet L=%6.2f R=%6.2f N\n",
                sim.time(), sim.torso_height(), a[0], a[1], sim.fallen() ? "yes" : "no", left, right);
}

}  // namespace

int main(int argc, char** argv) {
    std::string path = "nao-academics";
    double seconds = 10.0, stiffness = 1.0, every = 1.0;
    for (int i = 1; i < argc; ++i) {
        bool ok = true;
        if (!std::strcmp(argv[i], "--seconds")) ok = number_arg(argc, argv, i, seconds);
        else if (!std::strcmp(argv[i], "--stiffness")) ok = number_arg(argc, argv, i, stiffness);
        else if (!std::strcmp(argv[i], "--every")) ok = number_arg(argc, argv, i, every);
        else if (!std::strcmp(argv[i], "-h") || !std::strcmp(argv[i], "--help")) { usage(); return 0; }
        else if (argv[i][0] == '-') ok = false;
        else path = argv[i];
        if (!ok || !(every > 0) || !(seconds >= 0)) { usage(); return 2; }
    }

    std::string error;
    auto robot = kme::find_robot(path);
    if (!robot.robot) {
        std::fprintf(stderr, "kme-sim-check: %s\n", robot.diagnostics.first_error().c_str());
        return 2;
    }
    auto sim = kme::sim::MujocoSim::load(*robot.robot, &error);
    if (!sim) {
        std::fprintf(stderr, "kme-sim-check: %s\n", error.c_str());
        return 2;
    }
    sim->set_all_stiffness(stiffness);
    const double weight = sim->total_mass() * 9.81;
    const double h0 = sim->torso_height();
    std::printf("robot %s: %d joints, mass %.4f kg (weight %.2f N), timestep %.4f s, stiffness %.2f\n",
                robot.robot->name.c_str(), sim->joint_count(), sim->total_mass(), weight, sim->timestep(), stiffness);
    print_status(*sim);

    const auto wall0 = std::chrono::steady_clock::now();
    double next = every;
    while (sim->time() < seconds - 1e-9) {
        sim->step(std::min(every, seconds - sim->time()));
        if (sim->time() >= next - 1e-9) {
            print_status(*sim);
            next += every;
        }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

    const auto f = sim->foot_pressures();
    double sum = 0;
    for (double v : f) sum += v;
    std::printf("touch sensors N (Nao: LoLA order L FL FR RL RR, R FL FR RL RR):");
    for (double v : f) std::printf(" %.2f", v);
    std::printf("\nsum %.2f N = %.1f %% of weight; torso height %.4f m (start %.4f, change %+.4f); fallen %s\n",
                sum, 100.0 * sum / weight, sim->torso_height(), h0, sim->torso_height() - h0,
                sim->fallen() ? "yes" : "no");
    if (wall > 0)
        std::printf("speed: %.2f simulated s in %.3f wall s = %.1f x real time\n", sim->time(), wall,
                    sim->time() / wall);
    return sim->fallen() ? 1 : 0;
}
