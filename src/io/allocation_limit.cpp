// The global allocation functions, replaced so that AllocationLimit can refuse an allocation
// on its thread. Outside a limit they behave as the standard ones (malloc and free); the cost
// is one thread-local read per allocation.
#include "allocation_limit.h"

#include <malloc.h>

#include <cstdio>
#include <cstdlib>

namespace sonarslam::io
{
namespace
{
/// 0: no limit on this thread.
thread_local std::size_t currentLimit = 0;
/// Bytes allocated minus bytes freed on this thread since the limit began (it counts every
/// allocation, large or small: MRPT stores measurements in a std::deque, whose resize to a
/// corrupted count makes a million 512-byte blocks rather than one large one).
thread_local long long netBytes = 0;

[[noreturn]] void refuse(std::size_t size)
{
  const std::size_t limit = currentLimit;
  currentLimit = 0;  // building the exception must not be refused itself
  AllocationRefused refused(size, limit);
  currentLimit = limit;
  throw refused;
}

/// Counts the block against the active limit; frees it and throws when the limit is passed.
void* counted(void* p, std::size_t size)
{
  if (currentLimit == 0) return p;
  netBytes += static_cast<long long>(malloc_usable_size(p));
  if (netBytes > static_cast<long long>(currentLimit))
  {
    netBytes -= static_cast<long long>(malloc_usable_size(p));
    std::free(p);
    refuse(size);
  }
  return p;
}

void release(void* p) noexcept
{
  if (p && currentLimit != 0) netBytes -= static_cast<long long>(malloc_usable_size(p));
  std::free(p);
}

void* allocate(std::size_t size)
{
  if (currentLimit != 0 && size > currentLimit) refuse(size);
  if (size == 0) size = 1;
  for (;;)
  {
    if (void* p = std::malloc(size)) return counted(p, size);
    std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}

void* allocateAligned(std::size_t size, std::size_t alignment)
{
  if (currentLimit != 0 && size > currentLimit) refuse(size);
  if (size == 0) size = 1;
  // aligned_alloc needs a size that is a multiple of the alignment.
  const std::size_t rounded = (size + alignment - 1) / alignment * alignment;
  for (;;)
  {
    if (void* p = std::aligned_alloc(alignment, rounded)) return counted(p, size);
    std::new_handler handler = std::get_new_handler();
    if (!handler) throw std::bad_alloc();
    handler();
  }
}
}  // namespace

AllocationRefused::AllocationRefused(std::size_t requested, std::size_t limit)
{
  std::snprintf(message_, sizeof message_,
                "its stored lengths ask for more than %zu bytes of memory (refused at a block of "
                "%zu bytes), more than a rawlog of this size can hold",
                limit, requested);
}

AllocationLimit::AllocationLimit(std::size_t bytes) : previous_(currentLimit)
{
  if (previous_ == 0) netBytes = 0;
  currentLimit = bytes;
}

AllocationLimit::~AllocationLimit() { currentLimit = previous_; }

void releaseCounted(void* p) noexcept { release(p); }

}  // namespace sonarslam::io

// Under AddressSanitizer these replacements stay: they allocate with malloc, which ASan
// intercepts and checks (only its new/delete-mismatch reports are lost).
void* operator new(std::size_t size) { return sonarslam::io::allocate(size); }
void* operator new[](std::size_t size) { return sonarslam::io::allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept
{
  try
  {
    return sonarslam::io::allocate(size);
  }
  catch (...)
  {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept
{
  return operator new(size, tag);
}
void* operator new(std::size_t size, std::align_val_t alignment)
{
  return sonarslam::io::allocateAligned(size, static_cast<std::size_t>(alignment));
}
void* operator new[](std::size_t size, std::align_val_t alignment)
{
  return sonarslam::io::allocateAligned(size, static_cast<std::size_t>(alignment));
}
void operator delete(void* p) noexcept { sonarslam::io::releaseCounted(p); }
void operator delete[](void* p) noexcept { sonarslam::io::releaseCounted(p); }
void operator delete(void* p, std::size_t) noexcept { sonarslam::io::releaseCounted(p); }
void operator delete[](void* p, std::size_t) noexcept { sonarslam::io::releaseCounted(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { sonarslam::io::releaseCounted(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { sonarslam::io::releaseCounted(p); }
void operator delete(void* p, std::align_val_t) noexcept { sonarslam::io::releaseCounted(p); }
void operator delete[](void* p, std::align_val_t) noexcept { sonarslam::io::releaseCounted(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { sonarslam::io::releaseCounted(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { sonarslam::io::releaseCounted(p); }
