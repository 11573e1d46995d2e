// Benchmark cases of bfar (docs/architecture.md, *Performance*), shared by `bfar bench` and the
// plain Google Benchmark binary `bfar_benchmarks`: this header brings in the whole of bfar::bench.
//
// Every figure is a ratio to two peers measured in the same run, on the same
// inputs, compiled with the same flags:
//   naive     the per-cell window loop of the public CFEAR/BFAR code: for every
//             cell, loop over its training cells, sum (OS: std::nth_element on
//             a copy of the window), compare (naive_detector.hpp);
//   roofline  the memory floor: memcpy of the scan's bytes in and of a
//             mask-sized buffer out (roofline.hpp).
// Inputs are simulated scans with real statistics (input_scans.hpp) built before the
// timed loops and rotated: a pool of distinct scans larger than the last-level
// cache, one scan (or one batch) per iteration, so they are not cache-resident.
//
//   bfar::bench::BenchOptions options;        // every supported backend, every case
//   bfar::bench::Report report = bfar::bench::run(options);
//   for (const auto& r : report.results) ...  // median of 5 repetitions
//
//   cases.hpp         the cases (detector, input, naive peer)
//   suite.hpp         their Google Benchmark benchmarks, pools and detectors
//   report.hpp        run(): the suite run, as ratios to the peers
//   machine.hpp       the machine description of a report
//   system_info.hpp   what /proc and sysfs say (caches, memory, CPU)
#pragma once

#include "bfar/bench/cases.hpp"
#include "bfar/bench/machine.hpp"
#include "bfar/bench/naive_detector.hpp"
#include "bfar/bench/input_scans.hpp"
#include "bfar/bench/report.hpp"
#include "bfar/bench/roofline.hpp"
#include "bfar/bench/suite.hpp"
#include "bfar/bench/system_info.hpp"
