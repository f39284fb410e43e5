#include "load/assimp_api.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "core/error.h"

/* The runtime library's soname, read by the Makefile from the libassimp.so
 * whose headers this is compiled against (so the two agree); Debian 12's
 * libassimp5 otherwise. */
#ifndef ASSIMP_SONAME
#define ASSIMP_SONAME "libassimp.so.5"
#endif

static struct assimp_api api;
static bool loaded;
static char why[512]; /* what failed, when it did */
static pthread_once_t once = PTHREAD_ONCE_INIT;

static void load(void)
{
	void *h = dlopen(ASSIMP_SONAME, RTLD_NOW | RTLD_LOCAL);
	if (!h) {
		const char *e = dlerror();
		snprintf(why, sizeof why, "cannot load assimp (%s): %s", ASSIMP_SONAME,
			 e ? e : "not found");
		return;
	}
	/* a symbol's address into a function pointer: memcpy, as ISO C has no
	 * conversion between the two (POSIX guarantees they are alike) */
#define ASSIMP_LOAD(name)                                                            \
	do {                                                                         \
		void *sym = dlsym(h, "ai" #name);                                    \
		if (!sym) {                                                          \
			snprintf(why, sizeof why, "cannot load assimp: %s has no ai" #name, \
				 ASSIMP_SONAME);                                     \
			dlclose(h);                                                  \
			return;                                                      \
		}                                                                    \
		memcpy(&api.name, &sym, sizeof api.name);                            \
	} while (0);
	ASSIMP_FUNCTIONS(ASSIMP_LOAD)
#undef ASSIMP_LOAD
	loaded = true; /* kept open for the process's life */
}

const struct assimp_api *assimp_api_load(const char *path, struct srt_error *err)
{
	pthread_once(&once, load);
	if (loaded)
		return &api;
	error_fail(err, SRT_ERR_IO, "%s: %s", path, why);
	return NULL;
}

const struct assimp_api *assimp_api_loaded(void)
{
	return &api;
}
