// The proofline program allocates through jemalloc (Debian's libjemalloc), with
// transparent huge pages for its arenas and their metadata. A whole-ledger read
// (status, run --all, report) builds about 14 KB of documents and records per
// entry; with glibc's malloc and 4 KiB pages it spent about a third of its CPU in
// malloc and in the page faults of its heap (perf, 10⁴ claims), and `status` at 10⁴
// claims takes 0.64 s of CPU with this configuration against 1.07 s (README,
// performance). jemalloc reads this string when it starts, before any allocation,
// so no environment variable is needed. Where the kernel gives no transparent huge
// pages (THP "never") jemalloc uses 4 KiB pages as before. Sanitizer builds keep the
// sanitizer's allocator and do not compile this file.
extern "C" {
// NOLINTNEXTLINE: jemalloc's documented configuration symbol (jemalloc(3), TUNING).
const char* malloc_conf = "thp:always,metadata_thp:always";
}
