/* Importers in a child process (see isolate.h).
 *
 * Why fork and not a helper program started with posix_spawn: a helper
 * must be found both in the build tree and after an install (a path baked
 * in at build time, or one relative to /proc/self/exe, each with its own
 * ways to go wrong), the library would stop being one relocatable object,
 * and every import would pay an exec and a dynamic link of assimp. A fork
 * costs the copy of the parent's page tables (well under a millisecond for
 * a small parent, tens of milliseconds for one holding gigabytes) and
 * needs nothing on disk.
 *
 * Why fork is acceptable in a multi-threaded caller although the child
 * allocates and runs C++ (POSIX allows only async-signal-safe calls in
 * the child of a multi-threaded process): the locks the child can meet
 * are (1) malloc's and stdio's, which glibc's fork takes before and
 * resets after, so that malloc and free work in the child of a threaded
 * parent (a glibc guarantee, relied on by many programs); (2) assimp's
 * own, which no parent thread can hold, since the parent never runs
 * assimp: every import happens in a child; (3) anything else a parent
 * thread held at the instant of the fork (a lazily initialised locale of
 * libstdc++, say). Case 3 can only block the child, never the parent:
 * the child is then killed at the deadline and the import fails with a
 * time-out. The worst a threaded caller can see is a spurious time-out,
 * never a deadlock or a crash.
 *
 * Limits: RLIMIT_CPU (soft: SIGXCPU at the time limit, hard one second
 * later: SIGKILL) bounds a spinning child; the parent's deadline on every
 * read bounds a blocked one (it is killed with SIGKILL); RLIMIT_AS bounds
 * allocation, counted on top of the address space the child inherits
 * (/proc/self/statm), so a parent already holding a large scene does not
 * starve the import. Under AddressSanitizer or ThreadSanitizer, whose
 * shadow memory reserves terabytes of address space, RLIMIT_AS is not set.
 *
 * The child's stdout and stderr go to /dev/null (assimp's assertion
 * messages would otherwise reach the caller's terminal); it ends with
 * _exit, so that no atexit handler runs and none of the stdio buffers it
 * inherited is flushed a second time. Whatever assimp leaks on a failed
 * import is returned to the system with the child.
 */
#define _GNU_SOURCE /* pipe2, F_SETPIPE_SZ, vmsplice */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/uio.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "core/clock.h"
#include "core/error.h"
#include "load/isolate.h"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SHADOW_MEMORY 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
	__has_feature(memory_sanitizer)
#define SHADOW_MEMORY 1
#endif
#endif
#ifndef SHADOW_MEMORY
#define SHADOW_MEMORY 0
#endif

#define BASE_SECONDS 30.0
#define SECONDS_PER_MIB 1.0
#define MAX_SECONDS 1e6

/* A positive number from the environment variable name, in (0, max]. */
static bool env_number(const char *name, double max, double *out, bool *set,
		       struct srt_error *err)
{
	const char *s = getenv(name);
	*set = s && *s;
	if (!*set)
		return true;
	char *end;
	errno = 0;
	double v = strtod(s, &end);
	while (*end == ' ')
		end++;
	if (end == s || *end || errno || !(v > 0) || v > max)
		return error_fail(err, SRT_ERR_INVALID,
				"%s: must be a number in (0, %g], got \"%.64s\"", name, max, s);
	*out = v;
	return true;
}

bool isolate_default_limits(size_t size, struct isolate_limits *lim, struct srt_error *err)
{
	double seconds = BASE_SECONDS + SECONDS_PER_MIB * (double)size / (1 << 20);
	double mb = 0;
	bool set_s, set_m;
	if (!env_number("SEWERRT_IMPORT_SECONDS", MAX_SECONDS, &seconds, &set_s, err) ||
	    !env_number("SEWERRT_IMPORT_MEMORY_MB", 1e12, &mb, &set_m, err))
		return false;
	unsigned long long memory = 0;
	if (set_m) {
		memory = (unsigned long long)(mb * (1 << 20));
	} else {
		long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
		if (pages > 0 && page > 0)
			memory = (unsigned long long)pages * (unsigned long long)page;
	}
	*lim = (struct isolate_limits){.seconds = fmin(seconds, MAX_SECONDS), .memory = memory};
	return true;
}

/* The parent's address space in bytes (Linux), 0 when unknown. Read
 * before the fork: the child's share of it is what it inherits. */
static unsigned long long address_space(void)
{
	int fd = open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
	if (fd < 0)
		return 0;
	char buf[128];
	ssize_t n = read(fd, buf, sizeof buf - 1);
	close(fd);
	if (n <= 0)
		return 0;
	buf[n] = '\0';
	unsigned long long pages = strtoull(buf, NULL, 10);
	long page = sysconf(_SC_PAGESIZE);
	return page > 0 ? pages * (unsigned long long)page : 0;
}

static void set_limit(int resource, rlim_t soft, rlim_t hard)
{
	struct rlimit r;
	if (getrlimit(resource, &r) != 0)
		return;
	/* never above a limit the caller already set */
	if (r.rlim_max != RLIM_INFINITY && hard > r.rlim_max)
		hard = r.rlim_max;
	if (soft > hard)
		soft = hard;
	r.rlim_cur = soft;
	r.rlim_max = hard;
	setrlimit(resource, &r);
}

/* The child: nothing but the work and the limits; never returns. */
static _Noreturn void child_main(int fd, const struct isolate_limits *lim,
				 unsigned long long inherited, isolate_work *work, void *arg)
{
	/* the default action for every signal that ends a process: the
	 * parent's handlers (a crash reporter, a sanitizer's, a program's
	 * clean-up on SIGINT) must not run in the child, and the parent is
	 * to see the signal itself; none blocked, so that SIGXCPU arrives */
	static const int fatal[] = {SIGSEGV, SIGBUS, SIGABRT, SIGILL, SIGFPE, SIGTRAP,
				    SIGSYS, SIGXCPU, SIGXFSZ, SIGPIPE, SIGINT, SIGTERM,
				    SIGHUP, SIGQUIT, SIGALRM};
	struct sigaction dfl = {.sa_handler = SIG_DFL};
	sigemptyset(&dfl.sa_mask);
	for (size_t k = 0; k < sizeof fatal / sizeof fatal[0]; k++)
		sigaction(fatal[k], &dfl, NULL);
	sigset_t none;
	sigemptyset(&none);
	sigprocmask(SIG_SETMASK, &none, NULL);
	int null = open("/dev/null", O_WRONLY);
	if (null >= 0) {
		dup2(null, STDOUT_FILENO);
		dup2(null, STDERR_FILENO);
		if (null > STDERR_FILENO)
			close(null);
	}
	rlim_t cpu = (rlim_t)ceil(lim->seconds);
	set_limit(RLIMIT_CPU, cpu, cpu + 1);
	if (lim->memory && !SHADOW_MEMORY) {
		unsigned long long as = inherited + lim->memory;
		if (as >= inherited) /* no wrap-around */
			set_limit(RLIMIT_AS, (rlim_t)as, (rlim_t)as);
	}
	work(fd, arg);
	_exit(0);
}

bool isolate_memory_limited(void)
{
	return !SHADOW_MEMORY;
}

bool isolate_start(struct isolate *iso, const char *path, const struct isolate_limits *lim,
		   isolate_work *work, void *arg, struct srt_error *err)
{
	*iso = (struct isolate){.path = path, .lim = *lim, .fd = -1};
	int p[2];
	/* close-on-exec, so that a program another thread starts does not
	 * hold the write end open (the parent would not see the child's end) */
	if (pipe2(p, O_CLOEXEC) != 0)
		return error_fail(err, SRT_ERR_IO, "%s: cannot start the importer: %s", path,
				strerror(errno));
#ifdef F_SETPIPE_SZ
	/* a mesh is tens of megabytes: in 64 KiB (the default) the two
	 * processes take turns hundreds of times, which on a busy machine
	 * cost more than the copy; 1 MiB is Linux's default ceiling for an
	 * unprivileged process (fs.pipe-max-size). Failing, it stays 64 KiB. */
	fcntl(p[1], F_SETPIPE_SZ, 1 << 20);
#endif
	unsigned long long inherited = SHADOW_MEMORY ? 0 : address_space();
	iso->deadline = clock_seconds() + lim->seconds;
	pid_t pid = fork();
	if (pid < 0) {
		int e = errno;
		close(p[0]);
		close(p[1]);
		return error_fail(err, e == ENOMEM || e == EAGAIN ? SRT_ERR_NOMEM : SRT_ERR_IO,
				"%s: cannot start the importer: %s", path, strerror(e));
	}
	if (pid == 0) {
		close(p[0]);
		child_main(p[1], lim, inherited, work, arg);
	}
	close(p[1]);
	iso->pid = pid;
	iso->fd = p[0];
	return true;
}

bool isolate_write_all(int fd, const void *buf, size_t n)
{
	const char *b = buf;
	while (n > 0) {
		ssize_t w = write(fd, b, n);
		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0)
			return false;
		b += w;
		n -= (size_t)w;
	}
	return true;
}

bool isolate_send_frozen(int fd, const void *buf, size_t n)
{
#ifdef SPLICE_F_GIFT
	/* Linux: the pipe takes references to the pages instead of a copy
	 * (half the cost of the transfer: 0.05 s instead of 0.1 s for 21 MB
	 * on the machine of docs/testing.md) */
	const char *b = buf;
	while (n > 0) {
		struct iovec iov = {.iov_base = (void *)b, .iov_len = n};
		ssize_t w = vmsplice(fd, &iov, 1, 0);
		if (w < 0 && errno == EINTR)
			continue;
		if (w < 0 && (errno == EINVAL || errno == ENOSYS))
			break; /* not a pipe that splices: write it */
		if (w <= 0)
			return false;
		b += w;
		n -= (size_t)w;
	}
	return isolate_write_all(fd, b, n);
#else
	return isolate_write_all(fd, buf, n);
#endif
}

static const char *signal_name(int sig)
{
	static const struct { int sig; const char *name; } names[] = {
		{SIGSEGV, "SIGSEGV"}, {SIGBUS, "SIGBUS"}, {SIGABRT, "SIGABRT"},
		{SIGILL, "SIGILL"}, {SIGFPE, "SIGFPE"}, {SIGKILL, "SIGKILL"},
		{SIGTERM, "SIGTERM"}, {SIGXCPU, "SIGXCPU"}, {SIGXFSZ, "SIGXFSZ"},
		{SIGPIPE, "SIGPIPE"}, {SIGTRAP, "SIGTRAP"}, {SIGSYS, "SIGSYS"},
	};
	for (size_t k = 0; k < sizeof names / sizeof names[0]; k++)
		if (names[k].sig == sig)
			return names[k].name;
	return NULL;
}

/* Waits for the child until the deadline, then kills it. *killed: the
 * deadline passed. False when the status is lost (the caller reaps
 * children itself, or ignores SIGCHLD). */
static bool reap(struct isolate *iso, int *status, bool *killed)
{
	*killed = false;
	for (;;) {
		pid_t r = waitpid(iso->pid, status, WNOHANG);
		if (r == iso->pid)
			break;
		if (r < 0 && errno != EINTR) {
			iso->pid = 0;
			return false;
		}
		if (r == 0 && clock_seconds() >= iso->deadline) {
			kill(iso->pid, SIGKILL);
			*killed = true;
			while ((r = waitpid(iso->pid, status, 0)) < 0 && errno == EINTR)
				;
			if (r != iso->pid) {
				iso->pid = 0;
				return false;
			}
			break;
		}
		if (r == 0)
			nanosleep(&(struct timespec){.tv_nsec = 1000000}, NULL);
	}
	iso->pid = 0;
	return true;
}

static void close_fd(struct isolate *iso)
{
	if (iso->fd >= 0)
		close(iso->fd);
	iso->fd = -1;
}

/* The child is gone (or must go) without its whole result: say why. */
static bool fate(struct isolate *iso, bool timed_out, struct srt_error *err)
{
	close_fd(iso);
	if (timed_out && iso->pid > 0)
		kill(iso->pid, SIGKILL);
	int status = 0;
	bool killed = false;
	bool known = iso->pid > 0 && reap(iso, &status, &killed);
	const char *path = iso->path;
	if (timed_out || killed ||
	    (known && WIFSIGNALED(status) && WTERMSIG(status) == SIGXCPU))
		return error_fail(err, SRT_ERR_PARSE, "%s: the importer gave up after %g s",
				path, iso->lim.seconds);
	if (!known)
		return error_fail(err, SRT_ERR_PARSE, "%s: the importer ended without a result",
				path);
	if (WIFSIGNALED(status)) {
		const char *name = signal_name(WTERMSIG(status));
		if (name)
			return error_fail(err, SRT_ERR_PARSE, "%s: the importer crashed (%s)",
					path, name);
		return error_fail(err, SRT_ERR_PARSE, "%s: the importer crashed (signal %d)",
				path, WTERMSIG(status));
	}
	if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
		return error_fail(err, SRT_ERR_PARSE, "%s: the importer failed (exit status %d)",
				path, WEXITSTATUS(status));
	return error_fail(err, SRT_ERR_PARSE, "%s: the importer ended without a result", path);
}

bool isolate_read(struct isolate *iso, void *buf, size_t n, struct srt_error *err)
{
	char *b = buf;
	while (n > 0) {
		double left = iso->deadline - clock_seconds();
		if (left <= 0)
			return fate(iso, true, err);
		struct pollfd pfd = {.fd = iso->fd, .events = POLLIN};
		int ms = left > 1e6 ? 1000000000 : (int)ceil(left * 1000);
		int r = poll(&pfd, 1, ms);
		if (r < 0 && errno == EINTR)
			continue;
		if (r < 0)
			return fate(iso, false, err);
		if (r == 0)
			continue; /* the deadline is checked above */
		ssize_t got = read(iso->fd, b, n);
		if (got < 0 && (errno == EINTR || errno == EAGAIN))
			continue;
		if (got <= 0)
			return fate(iso, false, err);
		b += got;
		n -= (size_t)got;
	}
	return true;
}

bool isolate_finish(struct isolate *iso, struct srt_error *err)
{
	close_fd(iso);
	int status = 0;
	bool killed = false;
	if (iso->pid <= 0 || !reap(iso, &status, &killed))
		return true; /* status lost (SIGCHLD ignored): the result was whole */
	if (killed)
		return error_fail(err, SRT_ERR_PARSE, "%s: the importer gave up after %g s",
				iso->path, iso->lim.seconds);
	/* a child that wrote all but then did not end well: not trusted */
	if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
		return error_fail(err, SRT_ERR_PARSE, "%s: the importer did not end cleanly",
				iso->path);
	return true;
}

void isolate_abandon(struct isolate *iso)
{
	close_fd(iso);
	if (iso->pid > 0) {
		kill(iso->pid, SIGKILL);
		int status;
		while (waitpid(iso->pid, &status, 0) < 0 && errno == EINTR)
			;
	}
	iso->pid = 0;
}

void isolate_take_error(const struct srt_error *in, const char *path, const char *who,
			struct srt_error *err)
{
	if (!err)
		return;
	*err = *in;
	err->message[sizeof err->message - 1] = '\0';
	err->file[sizeof err->file - 1] = '\0';
	err->path[sizeof err->path - 1] = '\0';
	err->field[sizeof err->field - 1] = '\0';
	switch (err->code) {
	case SRT_ERR_IO: case SRT_ERR_PARSE: case SRT_ERR_INVALID: case SRT_ERR_NOMEM:
	case SRT_ERR_STATE:
		break;
	default:
		err->code = SRT_ERR_PARSE;
	}
	if (err->detail < 0 || (size_t)err->detail > strlen(err->message))
		err->detail = 0;
	if (err->line < 0 || err->column < 0)
		err->line = err->column = 0;
	if (!err->message[0])
		error_fail(err, SRT_ERR_PARSE, "%s: %s failed", path, who);
}

bool isolate_receive_failure(struct isolate *iso, uint32_t tail_magic, const char *who,
			     struct srt_error *err)
{
	struct srt_error e;
	uint32_t tail;
	if (!isolate_read(iso, &e, sizeof e, err) || !isolate_read(iso, &tail, sizeof tail, err))
		return false;
	if (tail != tail_magic) {
		isolate_abandon(iso);
		return error_fail(err, SRT_ERR_PARSE, "%s: %s's result is invalid: no end",
				  iso->path, who);
	}
	if (!isolate_finish(iso, err))
		return false;
	isolate_take_error(&e, iso->path, who, err);
	return false;
}
