#pragma once
// How many of this machine's cores nobody is using, measured from
// /proc/stat over a short interval: what a training compares its threads
// and ranks with before it starts, to say when the machine is too busy for
// them (measured, 2 threads with one of 2 cores busy train at about 0.35×
// their idle rate; 1 thread keeps its rate).
//
//   const double free = free_cores(0.2);   // e.g. 1.0 on 2 cores with one spinning process
namespace furrow {

// Idle cores (fractional) over `seconds`; the machine's core count where
// /proc/stat cannot be read.
double free_cores(double seconds);

}  // namespace furrow
