// Driver for LFDM's half-implicit solvers (benchmarks/lfdm_compare.py builds it against a
// temporary copy of ../shared/peers/lfdm/wheeled_vehicle_models; nothing of LFDM is copied
// here, this file only calls its public solver API as LFDM's own demos do).
//
//   lfdm_run VEHICLE.json TIRE.json [SUSPENSION.json] tm|nr INPUT.txt OUTPUT.csv|- REPEATS
//
// Compiled with -DLFDM_DOF=24 (d24SolverHalfImplicit, needs SUSPENSION.json) or
// -DLFDM_DOF=18 (d18SolverHalfImplicit, no suspension file). `tm`: TMeasy with its
// relaxation (tmeasy.json), `nr`: TMeasyNr (tmeasyNr.json). Time step 1 ms as in the demos.
// With OUTPUT.csv the run writes LFDM's CSV at 100 Hz (as the demos). With `-` nothing is
// written and the solve is repeated REPEATS times; each Solve() alone (construction and
// JSON/input parsing excluded) is timed with std::chrono::steady_clock and the line
//   steps=N solve_ns=t1,t2,...
// is printed (N = time steps of one solve).
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#if LFDM_DOF == 24
#include "dof24_halfImplicit.h"
using namespace d24;
using Solver = d24SolverHalfImplicit;
#define LFDM_NSUS 1
#else
#include "dof18_halfImplicit.h"
using namespace d18;
using Solver = d18SolverHalfImplicit;
#define LFDM_NSUS 0
#endif

static int usage(const char* prog) {
    std::cerr << "usage: " << prog << " VEHICLE TIRE" << (LFDM_NSUS ? " SUSPENSION" : "")
              << " tm|nr INPUT OUTPUT|- REPEATS\n";
    return 2;
}

static void setup(Solver& s, const std::vector<std::string>& a, bool nr) {
    TireType type = nr ? TireType::TMeasyNr : TireType::TMeasy;
#if LFDM_DOF == 24
    s.Construct(a[0], a[1], a[2], a[4], type);
#else
    s.Construct(a[0], a[1], a[4], type);
#endif
    s.SetTimeStep(1e-3);
    VehicleState veh;
#if LFDM_DOF == 24
    SuspensionState lf, rf, lr, rr;
    if (nr) {
        TMeasyNrState t1, t2, t3, t4;
        s.Initialize(veh, t1, t2, t3, t4, lf, rf, lr, rr);
    } else {
        TMeasyState t1, t2, t3, t4;
        s.Initialize(veh, t1, t2, t3, t4, lf, rf, lr, rr);
    }
#else
    if (nr) {
        TMeasyNrState t1, t2, t3, t4;
        s.Initialize(veh, t1, t2, t3, t4);
    } else {
        TMeasyState t1, t2, t3, t4;
        s.Initialize(veh, t1, t2, t3, t4);
    }
#endif
}

int main(int argc, char** argv) {
    const int nargs = 6 + LFDM_NSUS;
    if (argc != nargs + 1) {
        return usage(argv[0]);
    }
    // a: vehicle, tire, [suspension], type, input, output, repeats (suspension slot kept
    // empty for 18 DOF so that the indices below are the same)
    std::vector<std::string> a;
    for (int i = 1; i <= nargs; ++i) {
        a.emplace_back(argv[i]);
        if (!LFDM_NSUS && i == 2) {
            a.emplace_back("");
        }
    }
    const std::string type = a[3];
    const std::string input = a[4];
    const std::string output = a[5];
    const int repeats = std::atoi(a[6].c_str());
    if (type != "tm" && type != "nr") {
        return usage(argv[0]);
    }
    const bool nr = type == "nr";
    if (output != "-") {
        Solver s;
        setup(s, a, nr);
        s.SetOutput(output, 100);
        s.Solve();
        return 0;
    }
    std::vector<long long> ns;
    long long steps = 0;
    for (int r = 0; r < (repeats > 0 ? repeats : 1); ++r) {
        Solver s;
        setup(s, a, nr);
        steps = std::llround(s.GetEndT() / 1e-3);
        auto t0 = std::chrono::steady_clock::now();
        s.Solve();
        auto t1 = std::chrono::steady_clock::now();
        ns.push_back(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
    }
    std::cout << "steps=" << steps << " solve_ns=";
    for (size_t i = 0; i < ns.size(); ++i) {
        std::cout << (i ? "," : "") << ns[i];
    }
    std::cout << "\n";
    return 0;
}
