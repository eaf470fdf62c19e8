#pragma once
// Bounded memory while MRPT deserialises a rawlog entry (internal to the io stage).
//
// MRPT's deserialisers allocate whatever length a stored field claims: a corrupted element
// count in one CObservationRange made `sonarslam slam` construct 64 million measurements
// (4.5 GB, 35 s) before the entry failed to parse, and 17.6 GB in another case; on a robot
// computer that is an out-of-memory kill. While an AllocationLimit is alive on a thread, the
// thread's allocations may add up to at most its limit; the one that would pass it throws
// AllocationRefused (a std::bad_alloc) instead, which the reader reports as a corrupt entry. No legitimate object
// of a rawlog needs more memory than a small multiple of the file's own size.

#include <cstddef>
#include <new>

namespace sonarslam::io
{
/// Frees a block from the replaced operator new, uncounting it (used by operator delete).
void releaseCounted(void* p) noexcept;

/// Thrown for an allocation above the active limit; what() says how much was asked for.
class AllocationRefused : public std::bad_alloc
{
 public:
  AllocationRefused(std::size_t requested, std::size_t limit);
  const char* what() const noexcept override { return message_; }

 private:
  char message_[160];
};

/// Scoped: while alive, the allocations on this thread may add up (net of what is freed) to
/// at most `bytes`; the one that would pass it throws AllocationRefused. Limits nest; the
/// innermost applies, and the count runs from the outermost.
class AllocationLimit
{
 public:
  explicit AllocationLimit(std::size_t bytes);
  ~AllocationLimit();
  AllocationLimit(const AllocationLimit&) = delete;
  AllocationLimit& operator=(const AllocationLimit&) = delete;

 private:
  std::size_t previous_;
};

}  // namespace sonarslam::io
