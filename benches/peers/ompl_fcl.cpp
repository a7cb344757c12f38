// The peer asmc's motion planner is measured against: OMPL's RRTConnect with FCL's
// collision checks, on the problems `asmc bench-motion --export-peer` writes (the same
// spherized robot, allowed link pairs, obstacles, start and goal; see run.sh).
//
// Range and resolution are OMPL's defaults (0.2 and 0.01 of the space's extent); the
// termination condition is a plain function of the clock, so that no timer thread adds
// its overhead to each solve. Prints the same table as `asmc bench-motion`.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <fcl/fcl.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Joint {
    int parent;
    Eigen::Isometry3d origin;
    Eigen::Vector3d axis;
    bool prismatic;
    int variable;
    double multiplier, offset;
};

struct Sphere {
    int frame;
    Eigen::Vector3d centre;
    double radius;
    int link;
    bool moves;
};

struct Problem {
    std::string family, name;
    std::vector<int> planned;
    std::vector<double> start, goal, bounds;
    std::vector<std::shared_ptr<fcl::CollisionObjectd>> obstacles;
};

static Eigen::Isometry3d pose(std::istream &in) {
    double x, y, z, w, i, j, k;
    in >> x >> y >> z >> w >> i >> j >> k;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(w, i, j, k).normalized().toRotationMatrix();
    t.translation() = Eigen::Vector3d(x, y, z);
    return t;
}

struct Arm {
    std::vector<Joint> joints;
    std::vector<Sphere> spheres;
    std::vector<std::pair<int, int>> pairs;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    // One FCL object per sphere, moved at each check.
    std::vector<std::shared_ptr<fcl::CollisionObjectd>> objects;
    // Per link pair, the spheres of each link.
    std::map<int, std::vector<int>> of_link;
};

static bool read(const char *path, Arm &arm, std::vector<Problem> &problems, int &variables) {
    std::ifstream in(path);
    std::string word;
    in >> word;
    if (word != "asmc-peer") return false;
    int version, n;
    in >> version >> word >> variables >> word >> n;
    for (int k = 0; k < n; ++k) {
        Joint j;
        in >> word >> j.parent;
        j.origin = pose(in);
        int prismatic;
        in >> j.axis.x() >> j.axis.y() >> j.axis.z() >> prismatic >> j.variable >> j.multiplier >> j.offset;
        j.prismatic = prismatic;
        arm.joints.push_back(j);
    }
    in >> word >> n;
    for (int k = 0; k < n; ++k) {
        Sphere s;
        int moves;
        in >> word >> s.frame >> s.centre.x() >> s.centre.y() >> s.centre.z() >> s.radius >> s.link >> moves;
        s.moves = moves;
        arm.of_link[s.link].push_back(arm.spheres.size());
        arm.spheres.push_back(s);
        arm.objects.push_back(std::make_shared<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(s.radius)));
    }
    in >> word >> n;
    for (int k = 0; k < n; ++k) {
        int a, b;
        in >> word >> a >> b;
        arm.pairs.emplace_back(a, b);
    }
    in >> word;
    arm.base = pose(in);
    while (in >> word && word == "problem") {
        Problem p;
        in >> p.family >> p.name >> word >> n;
        p.planned.resize(n);
        for (auto &v : p.planned) in >> v;
        in >> word;
        p.start.resize(variables);
        for (auto &v : p.start) in >> v;
        in >> word;
        p.goal.resize(variables);
        for (auto &v : p.goal) in >> v;
        in >> word;
        p.bounds.resize(2 * n);
        for (auto &v : p.bounds) in >> v;
        in >> word >> n;
        for (int k = 0; k < n; ++k) {
            std::string kind;
            in >> kind;
            std::shared_ptr<fcl::CollisionGeometryd> shape;
            Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
            if (kind == "box") {
                at = pose(in);
                double x, y, z;
                in >> x >> y >> z;
                shape = std::make_shared<fcl::Boxd>(2 * x, 2 * y, 2 * z);
            } else if (kind == "cylinder") {
                at = pose(in);
                double h, r;
                in >> h >> r;
                shape = std::make_shared<fcl::Cylinderd>(r, 2 * h);
            } else {
                double x, y, z, r;
                in >> x >> y >> z >> r;
                at.translation() = Eigen::Vector3d(x, y, z);
                shape = std::make_shared<fcl::Sphered>(r);
            }
            auto object = std::make_shared<fcl::CollisionObjectd>(shape, at);
            object->computeAABB();
            p.obstacles.push_back(object);
        }
        problems.push_back(p);
    }
    return true;
}

struct Checker {
    const Arm &arm;
    const Problem &problem;
    long checks = 0;
    std::vector<double> q;
    std::vector<Eigen::Isometry3d> frames;

    bool valid(const std::vector<double> &planned) {
        ++checks;
        q = problem.start;
        for (size_t k = 0; k < planned.size(); ++k) q[problem.planned[k]] = planned[k];
        frames.assign(1, arm.base);
        for (const auto &j : arm.joints) {
            double value = j.variable >= 0 ? j.multiplier * q[j.variable] + j.offset : j.offset;
            Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
            if (j.prismatic)
                motion.translation() = j.axis * value;
            else
                motion.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
            frames.push_back(frames[j.parent] * j.origin * motion);
        }
        for (size_t s = 0; s < arm.spheres.size(); ++s) {
            const auto &sphere = arm.spheres[s];
            Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
            at.translation() = frames[sphere.frame] * sphere.centre;
            arm.objects[s]->setTransform(at);
            arm.objects[s]->computeAABB();
        }
        fcl::CollisionRequestd request;
        for (size_t s = 0; s < arm.spheres.size(); ++s) {
            if (!arm.spheres[s].moves) continue;
            for (const auto &o : problem.obstacles) {
                if (!arm.objects[s]->getAABB().overlap(o->getAABB())) continue;
                fcl::CollisionResultd result;
                if (fcl::collide(arm.objects[s].get(), o.get(), request, result) > 0) return false;
            }
        }
        for (const auto &[a, b] : arm.pairs) {
            for (int i : arm.of_link.at(a))
                for (int j : arm.of_link.at(b)) {
                    if (!arm.objects[i]->getAABB().overlap(arm.objects[j]->getAABB())) continue;
                    fcl::CollisionResultd result;
                    if (fcl::collide(arm.objects[i].get(), arm.objects[j].get(), request, result) > 0) return false;
                }
        }
        return true;
    }
};

struct Outcome {
    std::string family;
    bool valid = true, solved = false, raw_collides = false;
    double seconds = 0;
    long checks = 0;
};

static double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    size_t rank = std::min(v.size(), std::max<size_t>(1, (size_t)std::ceil(q * v.size())));
    return v[rank - 1];
}

int main(int argc, char **argv) {
    if (argc < 2) {
        std::cerr << "usage: ompl_fcl PROBLEMS.txt [TIMEOUT_MS]\n";
        return 2;
    }
    double timeout = argc > 2 ? std::atof(argv[2]) / 1000.0 : 1.0;
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(1);
    Arm arm;
    std::vector<Problem> problems;
    int variables = 0;
    if (!read(argv[1], arm, problems, variables)) {
        std::cerr << "not an asmc-peer file: " << argv[1] << "\n";
        return 2;
    }
    std::vector<Outcome> outcomes;
    for (const auto &p : problems) {
        Outcome out;
        out.family = p.family;
        const size_t n = p.planned.size();
        auto space = std::make_shared<ob::RealVectorStateSpace>(n);
        ob::RealVectorBounds bounds(n);
        for (size_t k = 0; k < n; ++k) {
            bounds.setLow(k, p.bounds[2 * k]);
            bounds.setHigh(k, p.bounds[2 * k + 1]);
        }
        space->setBounds(bounds);
        og::SimpleSetup setup(space);
        Checker checker{arm, p};
        std::vector<double> buffer(n);
        setup.setStateValidityChecker([&](const ob::State *state) {
            const auto *values = state->as<ob::RealVectorStateSpace::StateType>()->values;
            std::copy(values, values + n, buffer.begin());
            return checker.valid(buffer);
        });
        setup.getSpaceInformation()->setStateValidityCheckingResolution(0.01);
        auto planner = std::make_shared<og::RRTConnect>(setup.getSpaceInformation());
        setup.setPlanner(planner);
        ob::ScopedState<> start(space), goal(space);
        std::vector<double> s(n), g(n);
        for (size_t k = 0; k < n; ++k) {
            start[k] = s[k] = p.start[p.planned[k]];
            goal[k] = g[k] = p.goal[p.planned[k]];
        }
        if (!checker.valid(s) || !checker.valid(g)) {
            out.valid = false;
            outcomes.push_back(out);
            continue;
        }
        setup.setStartAndGoalStates(start, goal);
        setup.setup();
        checker.checks = 0;
        auto began = std::chrono::steady_clock::now();
        ob::PlannerTerminationCondition until([&] {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count() > timeout;
        });
        ob::PlannerStatus status = planner->solve(until);
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
        out.checks = checker.checks;
        out.solved = status == ob::PlannerStatus::EXACT_SOLUTION;
        if (out.solved) {
            // The raw path, re-checked every 0.01 rad.
            auto path = setup.getProblemDefinition()->getSolutionPath()->as<og::PathGeometric>();
            std::vector<double> a(n), b(n), q(n);
            for (size_t k = 0; k + 1 < path->getStateCount() && !out.raw_collides; ++k) {
                const auto *x = path->getState(k)->as<ob::RealVectorStateSpace::StateType>()->values;
                const auto *y = path->getState(k + 1)->as<ob::RealVectorStateSpace::StateType>()->values;
                double d = 0;
                for (size_t i = 0; i < n; ++i) d += (y[i] - x[i]) * (y[i] - x[i]);
                int steps = std::max(1, (int)std::ceil(std::sqrt(d) / 0.01));
                for (int t = 1; t <= steps && !out.raw_collides; ++t) {
                    for (size_t i = 0; i < n; ++i) q[i] = x[i] + (y[i] - x[i]) * t / steps;
                    out.raw_collides = !checker.valid(q);
                }
            }
        }
        outcomes.push_back(out);
    }
    std::map<std::string, std::vector<const Outcome *>> families;
    for (const auto &o : outcomes) families[o.family].push_back(&o);
    std::vector<std::pair<std::string, std::vector<const Outcome *>>> rows(families.begin(), families.end());
    std::vector<const Outcome *> all;
    for (const auto &o : outcomes) all.push_back(&o);
    rows.emplace_back("all", all);
    printf("%-24s %8s %9s %10s %10s %10s %12s %9s\n", "family", "solved", "of valid", "median ms", "p95 ms", "max ms",
           "checks/s", "raw hits");
    for (const auto &[family, list] : rows) {
        std::vector<double> times;
        size_t valid = 0, hits = 0;
        double planning = 0;
        long checks = 0;
        for (const auto *o : list) {
            if (!o->valid) continue;
            ++valid;
            planning += o->seconds;
            checks += o->checks;
            if (o->solved) {
                times.push_back(o->seconds);
                hits += o->raw_collides;
            }
        }
        std::string of = std::to_string(valid) + "/" + std::to_string(list.size());
        double max = times.empty() ? 0 : *std::max_element(times.begin(), times.end());
        printf("%-24s %8zu %9s %10.3f %10.3f %10.3f %12.0f %8.0f%%\n", family.c_str(), times.size(), of.c_str(),
               quantile(times, 0.5) * 1e3, quantile(times, 0.95) * 1e3, max * 1e3, planning > 0 ? checks / planning : 0,
               times.empty() ? 0 : 100.0 * hits / times.size());
    }
    return 0;
}
