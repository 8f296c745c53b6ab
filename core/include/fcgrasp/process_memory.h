#pragma once

// The allocator's policy for a process that plans one cloud after another.
//
// glibc returns a freed block of more than its mmap threshold (128 kB at first, raised to the
// largest freed one) to the system at once, and trims the heap when more than twice that is free
// at its top. A 300k-point cloud's buffers (7 MB of points, its index lists, PCL's copies) are
// then mapped again for the next cloud, and each new page costs a fault: on this project's
// 2-core VM, 25 ms for 8 MB (12 us a page). The planner nodelet measured 306 ms median on the
// 300k mug scan without this policy and 232 ms with it, the same grasps (ros/bench, the
// latency bench); `fcgrasp plan` 0.45 s against 0.40 s, for 2% more peak memory.
//
// KeepFreedMemory keeps freed memory for reuse instead: no block under 32 MB (glibc's largest
// threshold) is mapped on its own, and the heap is not trimmed. The process's resident memory
// then stays at its peak. It is process-wide: the tool calls it in main, and the nodelet when
// its ~keep_memory parameter is true (the default). A library never calls it on its own: the
// Python module does not.

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace fcgrasp {

/// Sets the policy above; returns false where the C library has no such setting (not glibc) or
/// refused it.
inline bool KeepFreedMemory() {
#if defined(__GLIBC__)
  constexpr int kLargestMmapThreshold = 32 * 1024 * 1024;
  const bool mmap = mallopt(M_MMAP_THRESHOLD, kLargestMmapThreshold) == 1;
  const bool trim = mallopt(M_TRIM_THRESHOLD, -1) == 1;  // -1: never trim
  return mmap && trim;
#else
  return false;
#endif
}

}  // namespace fcgrasp
