// ThreadSanitizer's built-in suppressions for every visim test (it calls this function at start-up
// when the binary defines it; other builds never do). Each entry is a library that is not built
// with ThreadSanitizer and synchronises in ways it cannot see, so its internal accesses show as
// races; visim's own code stays fully checked.
//
// - Embree and its TBB thread pool: TBB's workers hand memory to each other through TBB's own
//   spin locks and atomics, so freeing a scene (rtcReleaseScene) races, to ThreadSanitizer, with a
//   worker's earlier allocation.
// - GDAL, which tests reach through OpenCV's imwrite: it takes two of its own mutexes in both
//   orders (a lock-order report inside the library).

extern "C" const char* __tsan_default_suppressions() {
  return "race:libembree3.so\n"
         "race:libtbb.so\n"
         "deadlock:libgdal.so\n";
}
