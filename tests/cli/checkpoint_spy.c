/* LD_PRELOAD test helper for the run-level regression tests (tests/cli).
 *
 * It wraps rename(2), by which io/checkpoint.cpp moves a finished checkpoint.bin.tmp into place,
 * and acts only when the target ends in "/checkpoint.bin":
 *
 *   PRESSDEM_SPY_KEEP=1        after the k-th such rename (k = 1, 2, ...), hard-links the new
 *                              checkpoint as checkpoint.bin.<k>, so every checkpoint a run wrote
 *                              survives the ones written over it.
 *   PRESSDEM_SPY_SIGNAL=k:S    right after the k-th such rename, raises signal S (a number) in the
 *                              process: the run is interrupted at exactly the step of its k-th
 *                              checkpoint (S = 2: SIGINT as from Ctrl-C, 9: SIGKILL as a crash).
 *
 * Nothing else changes: the engine is the same binary, run through its own command line. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int count = 0;

static int ends_with(const char* s, const char* tail) {
  const size_t n = strlen(s), m = strlen(tail);
  return n >= m && strcmp(s + n - m, tail) == 0;
}

int rename(const char* from, const char* to) {
  static int (*real)(const char*, const char*) = NULL;
  if (!real) *(void**)(&real) = dlsym(RTLD_NEXT, "rename");  /* POSIX: stored through a void pointer */
  const int r = real(from, to);
  if (r != 0 || !(ends_with(to, "/checkpoint.bin") || strcmp(to, "checkpoint.bin") == 0)) return r;
  ++count;
  const char* keep = getenv("PRESSDEM_SPY_KEEP");
  if (keep && keep[0] == '1') {
    char copy[4096];
    snprintf(copy, sizeof copy, "%s.%d", to, count);
    unlink(copy);
    if (link(to, copy) != 0) perror("checkpoint_spy: link");
  }
  const char* sig = getenv("PRESSDEM_SPY_SIGNAL");
  int at = 0, signal_number = 0;
  if (sig && sscanf(sig, "%d:%d", &at, &signal_number) == 2 && at == count) raise(signal_number);
  return r;
}
