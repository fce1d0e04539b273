#include "codegen/planner/arena_planner.h"

#include <algorithm>
#include <cstdint>

namespace xfeat::codegen {
namespace {

constexpr int kNone = -1;

size_t align_up(size_t v, size_t a) { return (v + a - 1) / a * a; }

}  // namespace

GreedyArenaPlanner::GreedyArenaPlanner(void* scratch, size_t scratch_bytes, size_t alignment)
    : alignment_(alignment ? alignment : 1) {
  // Records first, then the sort order; both carved from the caller's scratch.
  capacity_ = static_cast<int>(scratch_bytes / kPerBufferBytes);
  records_ = static_cast<BufferRecord*>(scratch);
  order_ = reinterpret_cast<int*>(records_ + capacity_);
}

bool GreedyArenaPlanner::add_buffer(size_t size, int first_use, int last_use) {
  if (count_ >= capacity_ || last_use < first_use) return false;
  records_[count_] = BufferRecord{size, first_use, last_use, 0, kNone};
  ++count_;
  planned_ = false;
  return true;
}

bool GreedyArenaPlanner::lifetimes_overlap(int a, int b) const {
  return records_[a].first_use <= records_[b].last_use && records_[b].first_use <= records_[a].last_use;
}

void GreedyArenaPlanner::plan_if_needed() {
  if (planned_) return;
  for (int i = 0; i < count_; ++i) order_[i] = i;
  // Insertion sort keeps ties in the order added (determinism) without allocating.
  for (int i = 1; i < count_; ++i) {
    const int v = order_[i];
    int j = i - 1;
    while (j >= 0 && records_[order_[j]].size < records_[v].size) {
      order_[j + 1] = order_[j];
      --j;
    }
    order_[j + 1] = v;
  }

  int head = kNone;  // placed buffers, ascending offset
  for (int n = 0; n < count_; ++n) {
    const int cur = order_[n];
    BufferRecord& rec = records_[cur];
    // Walk the placed buffers by offset; a gap before the next live one that is large enough wins.
    size_t candidate = 0;
    for (int p = head; p != kNone; p = records_[p].next_by_offset) {
      if (!lifetimes_overlap(p, cur)) continue;
      if (records_[p].offset >= candidate + rec.size) break;  // fits before p
      candidate = std::max(candidate, align_up(records_[p].offset + records_[p].size, alignment_));
    }
    rec.offset = candidate;
    // Insert into the offset-ordered list.
    int* link = &head;
    while (*link != kNone && records_[*link].offset <= rec.offset) link = &records_[*link].next_by_offset;
    rec.next_by_offset = *link;
    *link = cur;
  }
  planned_ = true;
}

bool GreedyArenaPlanner::offset_of(int buffer, size_t* offset) {
  if (buffer < 0 || buffer >= count_) return false;
  plan_if_needed();
  *offset = records_[buffer].offset;
  return true;
}

size_t GreedyArenaPlanner::arena_bytes() {
  plan_if_needed();
  size_t end = 0;
  for (int i = 0; i < count_; ++i) end = std::max(end, records_[i].offset + records_[i].size);
  return align_up(end, alignment_);
}

bool GreedyArenaPlanner::any_buffers_overlap() {
  plan_if_needed();
  for (int a = 0; a < count_; ++a)
    for (int b = a + 1; b < count_; ++b) {
      if (!lifetimes_overlap(a, b) || records_[a].size == 0 || records_[b].size == 0) continue;
      const size_t a0 = records_[a].offset, a1 = a0 + records_[a].size;
      const size_t b0 = records_[b].offset, b1 = b0 + records_[b].size;
      if (a0 < b1 && b0 < a1) return true;
    }
  return false;
}

void GreedyArenaPlanner::print_plan(FILE* out) {
  plan_if_needed();
  const size_t total = arena_bytes();
  constexpr int kColumns = 64;
  int last_op = 0;
  for (int i = 0; i < count_; ++i) last_op = std::max(last_op, records_[i].last_use);
  for (int op = 0; op <= last_op; ++op) {
    char line[kColumns + 1];
    std::fill(line, line + kColumns, '.');
    line[kColumns] = '\0';
    for (int i = 0; i < count_; ++i) {
      if (records_[i].first_use > op || records_[i].last_use < op || total == 0) continue;
      const size_t c0 = records_[i].offset * kColumns / total;
      const size_t c1 = std::max(c0 + 1, (records_[i].offset + records_[i].size) * kColumns / total);
      const char mark = static_cast<char>(i < 26 ? 'a' + i : (i < 52 ? 'A' + i - 26 : '*'));
      for (size_t c = c0; c < c1 && c < static_cast<size_t>(kColumns); ++c) line[c] = mark;
    }
    std::fprintf(out, "%4d |%s|\n", op, line);
  }
}

}  // namespace xfeat::codegen
