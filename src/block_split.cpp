#include "shearjam/block_split.hpp"

#include <algorithm>
#include <stdexcept>

#include "shearjam/parallel.hpp"

namespace shearjam {

std::size_t block_count(std::size_t n, std::size_t block_particles) {
  if (block_particles == 0 || block_particles % kParticleChunk != 0)
    throw std::invalid_argument("block_count: block_particles must be a positive multiple of "
                                "kParticleChunk");
  const std::size_t nc = (n + kParticleChunk - 1) / kParticleChunk,
                    m = block_particles / kParticleChunk;
  return std::max<std::size_t>(1, (nc + m - 1) / m);
}

void BlockSplit::chunks_of(std::size_t b, std::vector<std::size_t>& out) const {
  out.clear();
  const std::size_t nc = (n + kParticleChunk - 1) / kParticleChunk;
  for (std::size_t q = b * tasks_per_block; q < std::min(nc, (b + 1) * tasks_per_block); ++q)
    out.push_back(chunk_at(q, nc));
  std::sort(out.begin(), out.end());
}

namespace {

// Each block's chunks and the local numbering of its particles (the chunks in increasing
// order; only the system's last chunk may be short, and it is the last of its block).
void local_numbering(std::size_t n, BlockSplit& s) {
  const std::size_t nb = s.blocks;
  std::vector<std::size_t> chunks;
  s.chunk_list.clear();
  s.chunk_start.assign(nb + 1, 0);
  s.local_of.assign(n, -1);
  for (std::size_t b = 0; b < nb; ++b) {
    s.chunks_of(b, chunks);
    std::size_t l = 0;
    for (std::size_t c : chunks) {
      s.chunk_list.push_back(static_cast<std::int32_t>(c));
      for (std::size_t i = c * kParticleChunk; i < std::min(n, (c + 1) * kParticleChunk); ++i)
        s.local_of[i] = static_cast<std::int32_t>(l++);
    }
    s.chunk_start[b + 1] = static_cast<std::int32_t>(s.chunk_list.size());
  }
}

// Each block's own pairs, its particles in increasing index: the list order restricted to the
// block, in its local numbering.
void own_pairs(const NeighborList& nl, std::size_t n, BlockSplit& s) {
  const std::int32_t *start = nl.start().data(), *nbr = nl.nbr().data();
  const std::int32_t *blk = s.block_of.data(), *loc = s.local_of.data();
  const std::size_t nb = s.blocks;
  s.own_start.assign(nb + 1, 0);
  s.own_first.clear();
  s.own_nbr.clear();
  for (std::size_t b = 0; b < nb; ++b) {
    for (auto q = static_cast<std::size_t>(s.chunk_start[b]);
         q < static_cast<std::size_t>(s.chunk_start[b + 1]); ++q) {
      const auto c = static_cast<std::size_t>(s.chunk_list[q]);
      for (std::size_t i = c * kParticleChunk; i < std::min(n, (c + 1) * kParticleChunk); ++i)
        for (std::int32_t k = start[i]; k < start[i + 1]; ++k)
          if (blk[nbr[k]] == static_cast<std::int32_t>(b)) {
            s.own_first.push_back(loc[i]);
            s.own_nbr.push_back(loc[nbr[k]]);
          }
    }
    s.own_start[b + 1] = static_cast<std::int32_t>(s.own_first.size());
  }
}

// The pairs between blocks sorted by group (hi, then lo), list order within a group (the
// list index is the key's low 32 bits), and the groups.
void groups(const NeighborList& nl, BlockSplit& s) {
  const std::int32_t *first = nl.first().data(), *nbr = nl.nbr().data();
  const std::int32_t* blk = s.block_of.data();
  const auto nb = static_cast<std::int64_t>(s.blocks);
  s.sort_keys.clear();
  for (std::size_t k = 0; k < nl.pairs(); ++k) {
    const std::int64_t a = blk[first[k]], b = blk[nbr[k]];
    if (a == b) continue;
    const std::int64_t group = std::max(a, b) * nb + std::min(a, b);
    s.sort_keys.push_back((group << 32) | static_cast<std::int64_t>(k));
  }
  std::sort(s.sort_keys.begin(), s.sort_keys.end());
  s.x_first.clear(), s.x_nbr.clear();
  s.g_lo.clear(), s.g_hi.clear(), s.g_start.clear();
  std::int64_t prev = -1;
  for (const std::int64_t key : s.sort_keys) {
    const std::int64_t group = key >> 32;
    const auto k = static_cast<std::size_t>(key & 0xffffffff);
    if (group != prev) {
      s.g_hi.push_back(static_cast<std::int32_t>(group / nb));
      s.g_lo.push_back(static_cast<std::int32_t>(group % nb));
      s.g_start.push_back(static_cast<std::int32_t>(s.x_first.size()));
      prev = group;
    }
    s.x_first.push_back(first[k]);
    s.x_nbr.push_back(nbr[k]);
  }
  s.g_start.push_back(static_cast<std::int32_t>(s.x_first.size()));
  s.hi_start.assign(s.blocks + 1, 0);
  for (const std::int32_t h : s.g_hi) ++s.hi_start[static_cast<std::size_t>(h) + 1];
  for (std::size_t b = 0; b < s.blocks; ++b) s.hi_start[b + 1] += s.hi_start[b];
}

// One slot per (particle, other block) of the pairs between blocks, ordered by block, particle
// and other block; each pair's two slots.
void slots(std::size_t n, BlockSplit& s) {
  const std::int32_t* blk = s.block_of.data();
  const auto nb = static_cast<std::int64_t>(s.blocks), nn = static_cast<std::int64_t>(n);
  // key: (block of the particle, particle, other block); blocks are two runs of increasing
  // index, so within a block the particle index orders as the block's chunks do
  const auto key = [&](std::int64_t i, std::int64_t other) {
    return (blk[i] * nn + i) * nb + other;
  };
  s.sort_keys.clear();
  for (std::size_t k = 0; k < s.x_first.size(); ++k) {
    s.sort_keys.push_back(key(s.x_first[k], blk[s.x_nbr[k]]));
    s.sort_keys.push_back(key(s.x_nbr[k], blk[s.x_first[k]]));
  }
  std::sort(s.sort_keys.begin(), s.sort_keys.end());
  s.sort_keys.erase(std::unique(s.sort_keys.begin(), s.sort_keys.end()), s.sort_keys.end());
  s.slot_particle.resize(s.sort_keys.size());
  s.slot_local.resize(s.sort_keys.size());
  s.slot_start.assign(s.blocks + 1, 0);
  s.slot_of.assign(n, -1); // the particle's first slot
  for (std::size_t q = s.sort_keys.size(); q-- > 0;) {
    const auto i = static_cast<std::int32_t>((s.sort_keys[q] / nb) % nn);
    s.slot_particle[q] = i;
    s.slot_local[q] = s.local_of[static_cast<std::size_t>(i)];
    s.slot_of[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(q);
    ++s.slot_start[static_cast<std::size_t>(blk[i]) + 1];
  }
  for (std::size_t b = 0; b < s.blocks; ++b) s.slot_start[b + 1] += s.slot_start[b];
  // a particle's slots are consecutive, other block increasing: find the one of `other`
  const auto slot = [&](std::int32_t i, std::int32_t other) {
    std::size_t q = static_cast<std::size_t>(s.slot_of[static_cast<std::size_t>(i)]);
    while (s.sort_keys[q] % nb != other) ++q;
    return static_cast<std::int32_t>(q);
  };
  s.x_sfirst.resize(s.x_first.size());
  s.x_snbr.resize(s.x_first.size());
  for (std::size_t k = 0; k < s.x_first.size(); ++k) {
    s.x_sfirst[k] = slot(s.x_first[k], blk[s.x_nbr[k]]);
    s.x_snbr[k] = slot(s.x_nbr[k], blk[s.x_first[k]]);
  }
}

// Each block's lowest and highest other block, and the blocks final after block k.
void finish_order(BlockSplit& s) {
  const std::size_t nb = s.blocks;
  s.min_partner.assign(nb, -1);
  s.max_partner.assign(nb, -1);
  for (std::size_t g = 0; g < s.groups(); ++g) {
    const std::int32_t lo = s.g_lo[g], hi = s.g_hi[g];
    for (const auto& [b, other] : {std::pair{lo, hi}, std::pair{hi, lo}}) {
      std::int32_t &mn = s.min_partner[static_cast<std::size_t>(b)],
                   &mx = s.max_partner[static_cast<std::size_t>(b)];
      mn = mn < 0 ? other : std::min(mn, other);
      mx = std::max(mx, other);
    }
  }
  s.fin_start.assign(nb + 1, 0);
  const auto last = [&](std::size_t q) {
    return static_cast<std::size_t>(std::max(static_cast<std::int32_t>(q), s.max_partner[q]));
  };
  for (std::size_t q = 0; q < nb; ++q) ++s.fin_start[last(q) + 1];
  for (std::size_t b = 0; b < nb; ++b) s.fin_start[b + 1] += s.fin_start[b];
  s.fin_block.resize(nb);
  std::vector<std::int32_t> fill(s.fin_start.begin(), s.fin_start.end() - 1);
  for (std::size_t q = 0; q < nb; ++q)
    s.fin_block[static_cast<std::size_t>(fill[last(q)]++)] = static_cast<std::int32_t>(q);
  // each block's groups, increasing
  s.block_group_start.assign(nb + 1, 0);
  for (std::size_t g = 0; g < s.groups(); ++g) {
    ++s.block_group_start[static_cast<std::size_t>(s.g_lo[g]) + 1];
    ++s.block_group_start[static_cast<std::size_t>(s.g_hi[g]) + 1];
  }
  for (std::size_t b = 0; b < nb; ++b) s.block_group_start[b + 1] += s.block_group_start[b];
  s.block_group.resize(2 * s.groups());
  fill.assign(s.block_group_start.begin(), s.block_group_start.end() - 1);
  for (std::size_t g = 0; g < s.groups(); ++g)
    for (const std::int32_t b : {s.g_lo[g], s.g_hi[g]})
      s.block_group[static_cast<std::size_t>(fill[static_cast<std::size_t>(b)]++)] =
          static_cast<std::int32_t>(g);
}

} // namespace

void split_pairs(const NeighborList& nl, std::size_t n, std::size_t block_particles,
                 BlockSplit& s) {
  if (nl.start().size() != n + 1)
    throw std::invalid_argument("split_pairs: the neighbour list is not built for these particles");
  if (nl.pairs() >= (std::size_t{1} << 32))
    throw std::invalid_argument("split_pairs: more than 2^32 listed pairs");
  s.n = n;
  s.tasks_per_block = block_particles / kParticleChunk;
  s.blocks = block_count(n, block_particles);
  if (s.blocks > 40000) // groups are keyed by hi blocks + lo in 31 bits (groups())
    throw std::invalid_argument("split_pairs: more than 40000 blocks");
  s.generation = nl.generation();
  const std::size_t nc = (n + kParticleChunk - 1) / kParticleChunk;
  s.block_of.assign(n, 0);
  for (std::size_t q = 0; q < nc; ++q) {
    const std::size_t c = chunk_at(q, nc);
    std::fill(s.block_of.begin() + static_cast<std::ptrdiff_t>(c * kParticleChunk),
              s.block_of.begin() +
                  static_cast<std::ptrdiff_t>(std::min(n, (c + 1) * kParticleChunk)),
              static_cast<std::int32_t>(q / s.tasks_per_block));
  }
  local_numbering(n, s);
  own_pairs(nl, n, s);
  groups(nl, s);
  slots(n, s);
  finish_order(s);
}

} // namespace shearjam
