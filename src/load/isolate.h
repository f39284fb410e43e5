/* Running an importer we do not trust (assimp, and later image or texture
 * decoders) in a child process under limits, so that its crashes, hangs,
 * aborts and runaway allocations end the child and become one error
 * naming the file (load/isolate.c says why a fork and not a helper
 * program). The child writes its result to a pipe; the parent reads it
 * with a deadline and must validate everything it reads. */
#ifndef SRT_LOAD_ISOLATE_H
#define SRT_LOAD_ISOLATE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "sewerrt/sewerrt.h"

struct isolate_limits {
	double seconds;              /* wall clock, and CPU time in the child */
	unsigned long long memory;   /* bytes of address space the child may add
					to what it inherits; 0: no limit */
};

/* The limits for a file of size bytes: SEWERRT_IMPORT_SECONDS and
 * SEWERRT_IMPORT_MEMORY_MB where set (docs/scene-format.md), else 30 s
 * plus 1 s a MiB of file, and the machine's physical memory. False with
 * err set when a variable is set to something else than a positive
 * number. */
bool isolate_default_limits(size_t size, struct isolate_limits *lim,
			    struct srt_error *err);

/* Whether the memory limit is applied in this build (not under the
 * sanitizers: see load/isolate.c). */
bool isolate_memory_limited(void);

struct isolate {
	const char *path;            /* named by the messages */
	struct isolate_limits lim;
	pid_t pid;                   /* 0 once reaped */
	int fd;                      /* the read end, -1 once closed */
	double deadline;             /* CLOCK_MONOTONIC seconds */
};

/* The child's work: write the result to fd (isolate_write_all) and
 * return; the child then ends with _exit(0), running no atexit handler
 * and flushing none of the parent's stdio. Its stdout and stderr are
 * /dev/null. */
typedef void isolate_work(int fd, void *arg);

/* Forks the child that runs work(fd, arg) under lim. False with err set
 * when no child could be started. */
bool isolate_start(struct isolate *iso, const char *path, const struct isolate_limits *lim,
		   isolate_work *work, void *arg, struct srt_error *err);

/* In the child: writes all n bytes; false when the parent has gone. */
bool isolate_write_all(int fd, const void *buf, size_t n);

/* The same for bytes that do not change until the child ends (heap
 * arrays it never touches again, not the stack): the pipe may hold their
 * pages rather than a copy (vmsplice). */
bool isolate_send_frozen(int fd, const void *buf, size_t n);

/* In the parent: reads exactly n bytes before the deadline. On a short
 * read the child is reaped (killed at the deadline) and err says what
 * became of it: "PATH: the importer crashed (SIGSEGV)", "PATH: the
 * importer gave up after 30 s", ... */
bool isolate_read(struct isolate *iso, void *buf, size_t n, struct srt_error *err);

/* Ends the child once its whole result has been read: true when it
 * exited with status 0 (else err says why). */
bool isolate_finish(struct isolate *iso, struct srt_error *err);

/* The error a child sent, made safe to use in *err: its strings
 * terminated, its code one the loaders give (else SRT_ERR_PARSE), its
 * detail offset inside the message, its place not negative; an empty
 * message becomes "PATH: WHO failed" ("the importer", "the image
 * decoder"). err may be NULL. */
void isolate_take_error(const struct srt_error *in, const char *path, const char *who,
			struct srt_error *err);

/* After a head that says the child failed: reads the error it sent and
 * the tail that must follow (tail_magic), ends the child and gives the
 * error (isolate_take_error). Returns false, always. */
bool isolate_receive_failure(struct isolate *iso, uint32_t tail_magic, const char *who,
			     struct srt_error *err);

/* Kills and reaps the child, when the parent stops reading early (a
 * result that failed validation). */
void isolate_abandon(struct isolate *iso);

#endif
