#pragma once
// The pair loop: elastic forces, torques, energy, elastic stress and contact counts over the
// neighbour list, written once. The shape (disk or rod) is chosen at run time, once per call,
// and compiled into separate loops so no branch or virtual call sits inside the pair loop.
#include <atomic>
#include <cstdint>
#include <vector>

#include "shearjam/block_split.hpp"
#include "shearjam/box.hpp"
#include "shearjam/geometry.hpp"
#include "shearjam/neighbor_list.hpp"
#include "shearjam/parallel.hpp"
#include "shearjam/particles.hpp"
#include "shearjam/species.hpp"

namespace shearjam {

// Totals of one evaluation.
struct ForceTotals {
  double virial[4] = {0, 0, 0, 0}; // sum over contacts of d_ij (x) F_ij, row-major xx,xy,yx,yy
  double energy = 0.0;             // total elastic energy (k_e)
  std::int64_t contacts = 0;       // contacting pairs
  std::int64_t by_type[3] = {0, 0, 0}; // tip-tip, tip-side, side-side
  std::int64_t crossed = 0;        // pairs whose spines intersect (blow-up)
  std::int32_t crossed_i = -1, crossed_j = -1; // first crossing pair found
};

// One particle's pair-kernel inputs in one cache line (rods' forces-only kernels): a pair then
// loads two lines instead of nine scattered doubles, and eight pairs' inputs are transposed
// in registers (pair_blocks.hpp). Rebuilt at every evaluation; the arithmetic is unchanged.
struct alignas(64) PackedParticle {
  double x, y, ux, uy, a, R, unused0, unused1;
};

// The disks' counterpart: x, y, R in half a cache line.
struct alignas(32) PackedDisk {
  double x, y, R, unused;
};

// Where a per-particle pass reads the forces, torques and spine directions of particles
// [b, e): fx[i - b] is particle i's (ForceField::rows).
struct ForceRows {
  const double *fx, *fy, *tau, *ux, *uy;
};

// A block's forces, torques and spine directions in its local numbering (forces_blocks.hpp):
// one slot of compute_forces_one_sweep's in-flight scratch.
struct BlockRows {
  double *fx, *fy, *tau, *ux, *uy;
};

// The forces-only kernels sum each particle's force (and torque) side by side in one row
// (src/pair_scatter.hpp): (fx, fy) for disks, (fx, fy, tau, unused) for rods; kSumRow doubles
// are kept per row, sum_width of them used.
inline constexpr std::size_t kSumRow = 4;

// Per-particle elastic force and torque (output of the pair loop), plus scratch.
struct ForceField {
  Doubles fx, fy, tau; // elastic force (k_e/2R_s) and torque (k_e) on each particle
  Doubles ux, uy;      // spine directions cos(theta), sin(theta); unset for disks
  bool disks = false;              // all particles are disks (alpha = 0)
  // Set by an owner whose particles never change shape (Heun): all_disks of them, so that an
  // evaluation does not count p.a again (-1: not known, counted at every evaluation; a pass
  // over N, 3% of a dilute disk step at N = 262144).
  int known_disks = -1;
  // Set by the same owner: its particles' per-species constants (species.hpp), which the
  // packing of the forces-only kernels then reads by type instead of p.R and p.a (off: the
  // arrays). The same bits either way.
  Species species;
  // Threads of the forces-only evaluations of large systems (forces_blocks.cpp: the same bits
  // for any count). From parallel_min particles on, and with more than one block of
  // block_particles, those evaluations go by blocks on every thread count, one included, so
  // that the bits never depend on it; below, the serial loop (one thread is faster there).
  int threads = 1;
  std::size_t parallel_min = 8192;             // = kParallelMin (parallel.hpp); tests lower it
  std::size_t block_particles = kBlockParticles; // block_split.hpp; tests lower it
  std::vector<PackedParticle> pack; // rods' serial forces-only kernels (resized once, not per step)
  std::vector<PackedDisk> disk_pack; // disks' serial forces-only kernels (resized once)
  // The serial forces-only kernels' sums, a row per particle (kSumRow), copied to fx, fy, tau
  // after the loop.
  Doubles pair_sums;
  BlockSplit split;                  // the list by blocks (rebuilt with the list)
  Doubles slot_sums; // per boundary slot, a row of sums (kSumRow) of the pairs between blocks
  // The evaluations by blocks' scratch (forces_blocks.cpp): per thread, one block's packed
  // inputs and sums in its local numbering (block_particles each), which stay in the core's L2
  // instead of arrays of N streamed through memory; per slot, its particle's packed inputs.
  std::vector<PackedParticle> block_pack, slot_pack;
  std::vector<PackedDisk> block_disk_pack, slot_disk_pack;
  Doubles block_sums; // (rows of kSumRow)
  std::vector<ForceTotals> tally;     // per-task blow-up counts
  // compute_forces_one_sweep: the second stage's tallies; per stage, each block's progress and
  // its groups still to run; the order of the blocks in the sweep (chosen per split; any
  // permutation gives the same bits) and its scratch
  std::vector<ForceTotals> tally2;
  std::vector<unsigned char> sweep_state;
  std::vector<std::int32_t> sweep_pending, sweep_order, sweep_alt, sweep_place;
  std::uint64_t sweep_generation = 0;
  // compute_forces_one_sweep's in-flight scratch (when `ring`): the forces of a block, from its
  // run to its finish, in one of ring_slots slots of block_particles (rods: also torques and
  // spine directions), reused most recently freed first, so that they stay in cache and are
  // never written to arrays of N; ring_slots is the most blocks in flight at once (the slots
  // are made as the first sweep of a split needs them: Sweep::take). A pass then reads them
  // through rows(), which `view` points at the run of particles being finished.
  bool ring = true;
  std::size_t ring_slots = 0, ring_block = 0; // slots made, of ring_block particles each
  Doubles ring_fx, ring_fy, ring_tau, ring_ux, ring_uy;
  std::vector<std::int32_t> ring_free, ring_of;
  struct View {
    bool on = false;
    std::size_t i0 = 0, i1 = 0; // particles [i0, i1), at rows.fx[0 ..) etc.
    ForceRows rows{};
  } view;
  void resize(std::size_t n) {
    for (auto* v : {&fx, &fy, &tau, &ux, &uy}) v->assign(n, 0.0);
  }
  // The forces, torques and spine directions of particles [b, e) for a per-particle pass: in
  // the in-flight scratch during a one-sweep finish (which must then cover [b, e)), else the
  // arrays of N.
  ForceRows rows(std::size_t b, std::size_t e) const {
    if (!view.on) return {fx.data() + b, fy.data() + b, tau.data() + b, ux.data() + b,
                          uy.data() + b};
    if (b < view.i0 || e > view.i1) rows_outside_view();
    const std::size_t o = b - view.i0;
    return {view.rows.fx + o, view.rows.fy + o, view.rows.tau + o, view.rows.ux + o,
            view.rows.uy + o};
  }
  [[noreturn]] static void rows_outside_view();
};

// One contact of an evaluation (recorded on request, for analysis and tests).
struct ContactRecord {
  std::int32_t i, j;         // i < j
  ContactType type;
  double dx, dy;             // minimum-image centre separation c_i - c_j
  double fx, fy;             // elastic force on i
  double s, t;               // closest points along the spines of i and j
};

// The forces-only evaluation (want_totals = false) of a large system by blocks on f.threads
// threads (forces_blocks.cpp); compute_forces calls it when uses_blocks(f, n). Same bits for
// every thread count; they differ from the serial loop's by the order of the sums only.
void compute_forces_blocks(const Particles& p, const Box& box, const NeighborList& nl,
                           ForceField& f, ForceTotals& tot, const ChunkPass* then = nullptr);
bool uses_blocks(const ForceField& f, std::size_t n);

// Whether every particle is a disk (alpha = 0): a vectorised count over p.a.
bool all_disks(const Particles& p);
// f.known_disks when set, else all_disks(p).
inline bool field_disks(const ForceField& f, const Particles& p) {
  return f.known_disks >= 0 ? f.known_disks == 1 : all_disks(p);
}

// Whether the torques need no zero fill: an owner that knows its particles are all disks
// (known_disks, Heun) has a torque array that only ever holds +0 (filled with +0 at resize and
// by every full evaluation; no disk kernel writes it; adding a disk's slot torque +0 to +0
// gives +0). Skipping the fills then changes no bit and takes 32 B per particle-step of memory
// traffic off a disk step at large N (docs/performance.md, session 18).
inline bool torques_stay_zero(const ForceField& f) { return f.disks && f.known_disks == 1; }

// The doubles of a row of sums that f's kernels use (see kSumRow).
inline std::size_t sum_width(const ForceField& f) { return f.disks ? 2 : 4; }

// Fills f.ux, f.uy (and f.disks) from p.theta. Called by compute_forces.
void spine_directions(const Particles& p, ForceField& f);

// Evaluates all contacts of the listed pairs. p_el = virial / L^2 (Eq. 20). With
// want_totals = false only forces and torques are computed (the Heun predictor stage). With
// want_totals and a non-null `contacts`, every contact is also recorded there (cleared first).
void compute_forces(const Particles& p, const Box& box, const NeighborList& nl, ForceField& f,
                    ForceTotals& tot, bool want_totals = true,
                    std::vector<ContactRecord>* contacts = nullptr);

// The forces-only evaluation (compute_forces with want_totals = false), and `then` over every
// particle, in runs of whole chunks, as soon as the particles' forces are final. By blocks,
// the pass runs inside the evaluation's own parallel region, block by block as each block is
// finished (forces_blocks.cpp), on the core that summed its forces and while they are in its
// cache; it may then write those particles' state (the corrector writes positions), since no
// pair still to be summed reads them. Otherwise it is for_chunks after the evaluation. `then`
// must be element-wise (the same bits for any split into runs). If spines crossed
// (tot.crossed > 0) the state is lost and the caller reports it: the serial loop then never
// calls `then`, by blocks it may have run on the blocks finished before.
void compute_forces_then(const Particles& p, const Box& box, const NeighborList& nl,
                         ForceField& f, ForceTotals& tot, const ChunkPass& then);

// The passes of compute_forces_one_sweep (views; the callables must outlive the call).
struct OneSweepPasses {
  ChunkPass first;  // after a block's first-stage forces are final (Heun: its predictor)
  ChunkPass second; // after its second-stage forces are final (Heun: its corrector)
  ChunkPass undo;   // takes a block that has had `second` back to where `first` left it
  const std::atomic<bool>* stop; // set by `first` when the second stage must not go on
};

// Both forces-only evaluations of a Heun step by blocks in one sweep: the first at box1 and
// the positions `first` finds, the second at box2 and the positions `first` leaves. On one
// thread (forces_one_sweep.cpp) each block's second-stage tasks run as soon as they can (its
// predicted neighbours' positions ready), so that its data is read from memory once per step.
// On f.threads > 1 (team_sweep, forces_blocks.cpp) both run in one parallel region, with one
// fork and join per step instead of two. The same bits as compute_forces_then(box1, first)
// followed by compute_forces_then(box2, second). Returns false when the second stage did not
// complete: `stop` was set, or spines crossed in the first (tot1.crossed > 0); then every block
// has had `first`, the blocks that had `second` have had `undo`, and the caller continues as
// after the first evaluation. `first` and `second` may run on several threads at once. The
// list must be valid for both stages (the caller's test).
bool compute_forces_one_sweep(const Particles& p, const Box& box1, const Box& box2,
                              const NeighborList& nl, ForceField& f, ForceTotals& tot1,
                              ForceTotals& tot2, const OneSweepPasses& pass);

} // namespace shearjam
