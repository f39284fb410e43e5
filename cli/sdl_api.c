#include "sdl_api.h"

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>

/* The runtime library's name (its soname): the one the Debian package
 * libsdl2-2.0-0 installs and SDL2's own build gives on every Linux. */
#define SDL_LIBRARY "libSDL2-2.0.so.0"

static struct sdl_api api;

const struct sdl_api *sdl_api_load(char *why, size_t n)
{
	static void *lib;
	if (lib)
		return &api;
	void *h = dlopen(SDL_LIBRARY, RTLD_NOW | RTLD_LOCAL);
	if (!h) {
		snprintf(why, n, "cannot load SDL2 (%s): %s", SDL_LIBRARY, dlerror());
		return NULL;
	}
	/* a symbol's address into a function pointer: memcpy, as ISO C has no
	 * conversion between the two (POSIX guarantees they are alike) */
#define LOAD(name)                                                                   \
	do {                                                                         \
		void *sym = dlsym(h, "SDL_" #name);                                  \
		if (!sym) {                                                          \
			snprintf(why, n, "%s has no SDL_" #name, SDL_LIBRARY);      \
			dlclose(h);                                                  \
			return NULL;                                                 \
		}                                                                    \
		memcpy(&api.name, &sym, sizeof api.name);                            \
	} while (0)
	LOAD(Init);
	LOAD(Quit);
	LOAD(GetError);
	LOAD(SetHint);
	LOAD(SetHintWithPriority);
	LOAD(GetDisplayUsableBounds);
	LOAD(CreateWindow);
	LOAD(DestroyWindow);
	LOAD(SetWindowTitle);
	LOAD(CreateRenderer);
	LOAD(DestroyRenderer);
	LOAD(CreateTexture);
	LOAD(DestroyTexture);
	LOAD(UpdateTexture);
	LOAD(RenderClear);
	LOAD(RenderCopy);
	LOAD(RenderPresent);
	LOAD(PollEvent);
	LOAD(Delay);
#undef LOAD
	lib = h; /* kept open for the process's life */
	return &api;
}
