// Greedy arena planner, after TensorFlow Lite Micro's GreedyMemoryPlanner.
//
// Buffers are added with their size and the first and last op that use them; the planner gives
// each an offset so that no two buffers alive at the same op overlap. Algorithm: buffers in order
// of decreasing size (ties: the order added), each placed at the lowest aligned offset of the
// first gap between the already-placed buffers that share its lifetime. Deterministic, O(n^2),
// and not guaranteed optimal: fragmentation can leave the arena above the peak of live bytes.
//
// The planner never allocates: it works in scratch memory the caller owns (stack or global),
// kPerBufferBytes per buffer. Usage:
//   alignas(8) unsigned char scratch[64 * GreedyArenaPlanner::kPerBufferBytes];
//   GreedyArenaPlanner planner(scratch, sizeof scratch, /*alignment=*/64);
//   planner.add_buffer(1000, 0, 3);            // buffer 0
//   planner.add_buffer(500, 2, 5);             // buffer 1
//   size_t offset; planner.offset_of(1, &offset);
//   size_t total = planner.arena_bytes();
#pragma once

#include <cstddef>
#include <cstdio>

namespace xfeat::codegen {

class GreedyArenaPlanner {
 public:
  struct BufferRecord {
    size_t size;
    int first_use, last_use;
    size_t offset;
    int next_by_offset;  // linked list of placed buffers, by offset, while planning
  };
  static constexpr size_t kPerBufferBytes = sizeof(BufferRecord) + sizeof(int);

  GreedyArenaPlanner(void* scratch, size_t scratch_bytes, size_t alignment);

  // False (and nothing added) when the scratch is full or the lifetime is empty.
  bool add_buffer(size_t size, int first_use, int last_use);
  int buffer_count() const { return count_; }
  int capacity() const { return capacity_; }

  bool offset_of(int buffer, size_t* offset);
  size_t arena_bytes();  // end of the highest placed buffer

  // Testing and reporting aids.
  bool any_buffers_overlap();  // true would be a planner bug
  void print_plan(FILE* out);  // one row per op: which buffers are live, as an ASCII timeline

 private:
  void plan_if_needed();
  bool lifetimes_overlap(int a, int b) const;

  BufferRecord* records_;
  int* order_;  // buffer indices by decreasing size
  int capacity_ = 0;
  int count_ = 0;
  size_t alignment_;
  bool planned_ = false;
};

}  // namespace xfeat::codegen
