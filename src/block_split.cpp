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

void split_pairs(const NeighborList& nl, std::size_t n, std::size_t block_particles,
                 BlockSplit& s) {
  if (nl.start().size() != n + 1)
    throw std::invalid_argument("split_pairs: the neighbour list is not built for these particles");
  s.n = n;
  s.tasks_per_block = block_particles / kParticleChunk;
  s.blocks = block_count(n, block_particles);
  s.generation = nl.generation();
  const std::size_t nc = (n + kParticleChunk - 1) / kParticleChunk, nb = s.blocks;
  const std::int32_t *start = nl.start().data(), *nbr = nl.nbr().data(), *first = nl.first().data();
  const std::size_t np = nl.pairs();
  s.block_of.assign(n, 0);
  for (std::size_t q = 0; q < nc; ++q) {
    const std::size_t c = chunk_at(q, nc);
    std::fill(s.block_of.begin() + static_cast<std::ptrdiff_t>(c * kParticleChunk),
              s.block_of.begin() +
                  static_cast<std::ptrdiff_t>(std::min(n, (c + 1) * kParticleChunk)),
              static_cast<std::int32_t>(q / s.tasks_per_block));
  }
  const std::int32_t* blk = s.block_of.data();
  // each block's own pairs, its particles in increasing index: the list order restricted
  s.own_start.assign(nb + 1, 0);
  s.own_first.clear();
  s.own_nbr.clear();
  s.boundary.clear();
  s.boundary_start.assign(nb + 1, 0);
  s.slot_of.assign(n, -1);
  std::vector<std::size_t> chunks;
  s.chunk_list.clear();
  s.chunk_start.assign(nb + 1, 0);
  for (std::size_t b = 0; b < nb; ++b) {
    s.chunks_of(b, chunks);
    for (std::size_t c : chunks) s.chunk_list.push_back(static_cast<std::int32_t>(c));
    s.chunk_start[b + 1] = static_cast<std::int32_t>(s.chunk_list.size());
    for (std::size_t c : chunks)
      for (std::size_t i = c * kParticleChunk; i < std::min(n, (c + 1) * kParticleChunk); ++i)
        for (std::int32_t k = start[i]; k < start[i + 1]; ++k)
          if (blk[nbr[k]] == static_cast<std::int32_t>(b)) {
            s.own_first.push_back(static_cast<std::int32_t>(i));
            s.own_nbr.push_back(nbr[k]);
          }
    s.own_start[b + 1] = static_cast<std::int32_t>(s.own_first.size());
  }
  // boundary particles, those with a pair to another block (marked -2), get their slots block
  // by block, in increasing index within a block
  for (std::size_t k = 0; k < np; ++k)
    if (blk[first[k]] != blk[nbr[k]]) s.slot_of[first[k]] = s.slot_of[nbr[k]] = -2;
  for (std::size_t b = 0; b < nb; ++b) {
    for (std::int32_t q = s.chunk_start[b]; q < s.chunk_start[b + 1]; ++q) {
      const auto c = static_cast<std::size_t>(s.chunk_list[q]);
      for (std::size_t i = c * kParticleChunk; i < std::min(n, (c + 1) * kParticleChunk); ++i)
        if (s.slot_of[i] == -2) {
          s.slot_of[i] = static_cast<std::int32_t>(s.boundary.size());
          s.boundary.push_back(static_cast<std::int32_t>(i));
        }
    }
    s.boundary_start[b + 1] = static_cast<std::int32_t>(s.boundary.size());
  }
  s.x_first.clear(), s.x_nbr.clear(), s.x_sfirst.clear(), s.x_snbr.clear();
  for (std::size_t k = 0; k < np; ++k) {
    const std::int32_t i = first[k], j = nbr[k];
    if (blk[i] == blk[j]) continue;
    s.x_first.push_back(i);
    s.x_nbr.push_back(j);
    s.x_sfirst.push_back(s.slot_of[i]);
    s.x_snbr.push_back(s.slot_of[j]);
  }
}

} // namespace shearjam
