// The neighbour list split by blocks (block_split.hpp), checked against its definition pair by
// pair: every listed pair exactly once, either among its block's own pairs (both particles in
// the block, in list order) or among the pairs between blocks (grouped by their two blocks,
// groups ordered by the higher block then the lower, list order within a group), with one slot
// per particle and other block it has pairs with, ordered by block, particle and other block,
// and the blocks each block's forces wait for. And the blocks are regions of space for a
// row-ordered system: few pairs cross between them.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "sheared_state.hpp"
#include "shearjam/block_split.hpp"
#include "shearjam/parallel.hpp"

using namespace shearjam;

namespace {

// Block of each particle straight from the definition: the q-th task of the interleaved
// chunk order belongs to block q / (block / kParticleChunk).
std::vector<std::size_t> blocks_by_definition(std::size_t n, std::size_t block) {
  const std::size_t nc = (n + kParticleChunk - 1) / kParticleChunk;
  std::vector<std::size_t> b(n);
  for (std::size_t q = 0; q < nc; ++q)
    for (std::size_t i = chunk_at(q, nc) * kParticleChunk;
         i < std::min(n, (chunk_at(q, nc) + 1) * kParticleChunk); ++i)
      b[i] = q / (block / kParticleChunk);
  return b;
}

void check_split(const NeighborList& nl, std::size_t n, std::size_t block) {
  BlockSplit s;
  split_pairs(nl, n, block, s);
  const std::vector<std::size_t> blk = blocks_by_definition(n, block);
  ASSERT_EQ(s.blocks, *std::max_element(blk.begin(), blk.end()) + 1);
  ASSERT_EQ(s.blocks, block_count(n, block));
  // chunks: every particle in exactly the block of its definition
  std::vector<int> seen(n, 0);
  for (std::size_t b = 0; b < s.blocks; ++b)
    for (std::int32_t q = s.chunk_start[b]; q < s.chunk_start[b + 1]; ++q) {
      if (q > s.chunk_start[b]) {
        EXPECT_LT(s.chunk_list[q - 1], s.chunk_list[q]);
      }
      const std::size_t c = static_cast<std::size_t>(s.chunk_list[q]);
      for (std::size_t i = c * kParticleChunk; i < std::min(n, (c + 1) * kParticleChunk); ++i) {
        ++seen[i];
        EXPECT_EQ(blk[i], b);
      }
    }
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(seen[i], 1) << i;
  // the local numbering by definition: a block's particles counted in increasing index
  std::vector<std::int32_t> local(n), count(s.blocks, 0);
  for (std::size_t i = 0; i < n; ++i) local[i] = count[blk[i]]++;
  // pairs: the list's own pairs of each block and the pairs between, each in list order
  std::vector<std::vector<std::pair<int, int>>> own(s.blocks);
  // the pairs between blocks by definition: group (hi, lo) -> its pairs in list order; each
  // particle's other blocks
  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::pair<int, int>>> between;
  std::vector<std::set<std::size_t>> others(n);
  for (std::size_t k = 0; k < nl.pairs(); ++k) {
    const int i = nl.first()[k], j = nl.nbr()[k];
    if (blk[i] == blk[j]) {
      own[blk[i]].push_back({i, j});
    } else {
      between[{std::max(blk[i], blk[j]), std::min(blk[i], blk[j])}].push_back({i, j});
      others[i].insert(blk[j]);
      others[j].insert(blk[i]);
    }
  }
  for (std::size_t b = 0; b < s.blocks; ++b) {
    ASSERT_EQ(static_cast<std::size_t>(s.own_start[b + 1] - s.own_start[b]), own[b].size());
    for (std::size_t q = 0; q < own[b].size(); ++q) {
      const std::size_t k = static_cast<std::size_t>(s.own_start[b]) + q;
      // local indices: the particle's place among its block's particles in increasing order
      EXPECT_EQ(s.particle_of(b, s.own_first[k]), own[b][q].first);
      EXPECT_EQ(s.particle_of(b, s.own_nbr[k]), own[b][q].second);
      EXPECT_EQ(s.own_first[k], local[static_cast<std::size_t>(own[b][q].first)]);
      EXPECT_EQ(s.own_nbr[k], local[static_cast<std::size_t>(own[b][q].second)]);
    }
  }
  // slots: (block, particle, other block) in increasing order
  std::vector<std::size_t> slot_base(n, 0);
  std::size_t nslot = 0;
  std::vector<std::size_t> slot_start(s.blocks + 1, 0);
  for (std::size_t b = 0; b < s.blocks; ++b) {
    for (std::size_t i = 0; i < n; ++i)
      if (blk[i] == b && !others[i].empty()) {
        slot_base[i] = nslot;
        for (std::size_t o = 0; o < others[i].size(); ++o) {
          ASSERT_LT(nslot, s.slot_particle.size());
          EXPECT_EQ(s.slot_local[nslot], local[i]);
          EXPECT_EQ(s.slot_particle[nslot++], static_cast<std::int32_t>(i));
        }
      }
    slot_start[b + 1] = nslot;
  }
  ASSERT_EQ(s.slot_particle.size(), nslot);
  for (std::size_t b = 0; b <= s.blocks; ++b)
    EXPECT_EQ(static_cast<std::size_t>(s.slot_start[b]), slot_start[b]);
  const auto slot_of = [&](int i, std::size_t other) {
    return static_cast<std::int32_t>(
        slot_base[i] + static_cast<std::size_t>(std::distance(
                           others[i].begin(), others[i].find(other))));
  };
  // groups and their pairs, with each pair's two slots
  ASSERT_EQ(s.groups(), between.size());
  std::size_t g = 0, k = 0;
  std::vector<std::size_t> hi_count(s.blocks + 1, 0), last(s.blocks);
  for (std::size_t q = 0; q < s.blocks; ++q) last[q] = q;
  for (const auto& [key, pairs] : between) {
    EXPECT_EQ(s.g_hi[g], static_cast<std::int32_t>(key.first));
    EXPECT_EQ(s.g_lo[g], static_cast<std::int32_t>(key.second));
    EXPECT_EQ(static_cast<std::size_t>(s.g_start[g]), k);
    ++hi_count[key.first + 1];
    last[key.second] = std::max(last[key.second], key.first);
    for (const auto& [i, j] : pairs) {
      EXPECT_EQ(s.x_first[k], i);
      EXPECT_EQ(s.x_nbr[k], j);
      EXPECT_EQ(s.x_sfirst[k], slot_of(i, blk[j]));
      EXPECT_EQ(s.x_snbr[k], slot_of(j, blk[i]));
      ++k;
    }
    ++g;
  }
  ASSERT_EQ(s.x_first.size(), k);
  EXPECT_EQ(static_cast<std::size_t>(s.g_start[g]), k);
  for (std::size_t b = 0; b < s.blocks; ++b) {
    hi_count[b + 1] += hi_count[b];
    EXPECT_EQ(static_cast<std::size_t>(s.hi_start[b + 1]), hi_count[b + 1]);
  }
  // each block once among the blocks final after block last(q) = max(q, its groups' hi)
  std::vector<int> finished(s.blocks, 0);
  for (std::size_t kk = 0; kk < s.blocks; ++kk)
    for (std::int32_t r = s.fin_start[kk]; r < s.fin_start[kk + 1]; ++r) {
      const auto q = static_cast<std::size_t>(s.fin_block[r]);
      ++finished[q];
      EXPECT_EQ(last[q], kk) << "block " << q;
    }
  for (std::size_t q = 0; q < s.blocks; ++q) EXPECT_EQ(finished[q], 1) << q;
  // each block's groups (as lo or hi), increasing: what the one-sweep schedule walks
  ASSERT_EQ(s.block_group_start.size(), s.blocks + 1);
  for (std::size_t q = 0; q < s.blocks; ++q) {
    std::vector<std::int32_t> expect;
    for (std::size_t gg = 0; gg < s.groups(); ++gg)
      if (s.g_lo[gg] == static_cast<std::int32_t>(q) || s.g_hi[gg] == static_cast<std::int32_t>(q))
        expect.push_back(static_cast<std::int32_t>(gg));
    const std::vector<std::int32_t> got(s.block_group.begin() + s.block_group_start[q],
                                        s.block_group.begin() + s.block_group_start[q + 1]);
    EXPECT_EQ(got, expect) << "block " << q;
  }
  // with bands of 256 particles (~4 rows of rods), some particles reach two other blocks:
  // the case of several slots per particle is exercised
  if (block == 256) {
    EXPECT_TRUE(std::any_of(others.begin(), others.end(), [](const auto& o) { return o.size() > 1; }));
  }
}

} // namespace

TEST(BlockSplit, MatchesItsDefinitionPairByPair) {
  // 1000 particles: an odd last chunk (232 particles) and, with 512, an odd last block
  for (double alpha : {0.0, 4.0}) {
    System s = testing_support::sheared(1000, alpha, alpha == 0.0 ? 0.84 : 0.90, 1e-3, 50);
    for (std::size_t block : {256, 512, 768, 1024}) check_split(s.nlist, s.particles.size(), block);
  }
}

TEST(BlockSplit, BlockSizeMustBeWholeChunks) {
  EXPECT_THROW(block_count(1000, 100), std::invalid_argument);
  EXPECT_THROW(block_count(1000, 0), std::invalid_argument);
  EXPECT_EQ(block_count(1000, 256), 4u);
  EXPECT_EQ(block_count(16384, kBlockParticles), 2u);
  EXPECT_EQ(block_count(8192, kBlockParticles), 1u);
}

// A random start of 32768 rods is numbered along rows (init.hpp): its 4 blocks of 8192 are
// bands of the box, since each block takes the same rows from both species' halves of the
// index range. A pair crosses between blocks when it spans one of the 4 band edges: a fraction
// of about 4 <|dy|> / L = 4 x 2.5 / 522 = 1.9% of the pairs (L = 522 at phi 0.85; rods of
// length up to 7 listed at a mean |dy| ~ 2.5); measured 2.0%, bound 3%. The same start
// numbered at random gives 75% (1 - 1/4, measured): what the bound guards against.
TEST(BlockSplit, BlocksAreBandsOfTheBox) {
  Config c;
  c.system.N = 32768;
  c.system.alpha = 4.0;
  c.system.phi = 0.85;
  System s(c);
  BlockSplit b;
  s.nlist.invalidate();
  EXPECT_THROW(split_pairs(NeighborList(), s.particles.size(), kBlockParticles, b),
               std::invalid_argument); // a list never built
  s.nlist.build(s.particles, s.box, s.strain());
  split_pairs(s.nlist, s.particles.size(), kBlockParticles, b);
  ASSERT_EQ(b.blocks, 4u);
  const double between =
      static_cast<double>(b.x_first.size()) / static_cast<double>(s.nlist.pairs());
  EXPECT_LT(between, 0.03);
  EXPECT_GT(between, 0.0);
}
