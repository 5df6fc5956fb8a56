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

/* Stores 8 floats as halves at `index` (in half8) of `pointer`, which must be 16-byte aligned (a buffer's
 * start). On a CPU device it is a streaming (non-temporal) store, for a buffer that is written whole and
 * that the next kernel reads from memory anyway, being larger than the caches: a plain store first reads
 * each line it writes (write-allocate), and the fast filter's boxes spent a third of their traffic on it.
 * Elsewhere a plain vstore_half8. */
#if defined(CPU_DEVICE) && defined(__has_builtin)
#if __has_builtin(__builtin_nontemporal_store)
#define STREAM_HALF8(value, index, pointer)                                     \
  do {                                                                          \
    ushort8 bits_;                                                              \
    vstore_half8((value), 0, (__private half*)&bits_);                          \
    __builtin_nontemporal_store(bits_, (__global ushort8*)(pointer) + (index)); \
  } while (0)
#endif
#endif
#ifndef STREAM_HALF8
#define STREAM_HALF8(value, index, pointer) vstore_half8((value), (index), (pointer))
#endif
