/* A hint that the cache line holding address p will be read (PREFETCH_READ) or written (PREFETCH_WRITE)
 * soon. OpenCL's own prefetch() is such a hint, but PoCL compiles it to nothing, so on a CPU device
 * (CPU_DEVICE, defined by the program cache) the compiler's builtin is used; elsewhere the hint is dropped,
 * as a GPU hides memory latency by switching between threads. */
#if defined(CPU_DEVICE) && defined(__has_builtin)
#if __has_builtin(__builtin_prefetch)
#define PREFETCH_READ(p) __builtin_prefetch((p), 0, 3)
#define PREFETCH_WRITE(p) __builtin_prefetch((p), 1, 3)
#endif
#endif
#ifndef PREFETCH_READ
#define PREFETCH_READ(p)
#define PREFETCH_WRITE(p)
#endif
