// Large tables that are written once, cell by cell: the solver's policy and
// its ring of time slices (tens of MB at the default grid).
#pragma once

#include <cstddef>

namespace rover {

// Asks the kernel to back [p, p + bytes) with transparent huge pages, before
// anything in it is touched: with 4 KiB pages a solve spends about a tenth of
// its time in first-touch page faults (11,000 of them for the primitive set
// at the default grid), and two threads fault into the same address space.
// Only the 2 MiB-aligned part of the range is advised; a no-op where the
// system has no such advice, and any failure is ignored (it is a hint).
void advise_huge_pages(void *p, std::size_t bytes) noexcept;

}  // namespace rover
