/* SDL2 opened at run time, by the preview window alone (cli/preview.c).
 *
 * Linked in, SDL2 and the fifty libraries it needs (X11, Wayland, ALSA,
 * PulseAudio, D-Bus...) were mapped and relocated at every start of the
 * program, most of its start-up time, for a window most runs never open.
 * The program now loads it with dlopen when --view asks for a window; its
 * header still gives the types, so the calls are checked as before. */
#ifndef SEWERRT_CLI_SDL_API_H
#define SEWERRT_CLI_SDL_API_H

#include <SDL.h>
#include <stdbool.h>
#include <stddef.h>

/* The functions the preview calls, by SDL's names less the prefix. */
struct sdl_api {
	int (*Init)(Uint32 flags);
	void (*Quit)(void);
	const char *(*GetError)(void);
	SDL_bool (*SetHint)(const char *name, const char *value);
	SDL_bool (*SetHintWithPriority)(const char *name, const char *value,
					SDL_HintPriority priority);
	int (*GetDisplayUsableBounds)(int display, SDL_Rect *rect);
	SDL_Window *(*CreateWindow)(const char *title, int x, int y, int w, int h, Uint32 flags);
	void (*DestroyWindow)(SDL_Window *window);
	void (*SetWindowTitle)(SDL_Window *window, const char *title);
	SDL_Renderer *(*CreateRenderer)(SDL_Window *window, int index, Uint32 flags);
	void (*DestroyRenderer)(SDL_Renderer *renderer);
	SDL_Texture *(*CreateTexture)(SDL_Renderer *renderer, Uint32 format, int access, int w,
				      int h);
	void (*DestroyTexture)(SDL_Texture *texture);
	int (*UpdateTexture)(SDL_Texture *texture, const SDL_Rect *rect, const void *pixels,
			     int pitch);
	int (*RenderClear)(SDL_Renderer *renderer);
	int (*RenderCopy)(SDL_Renderer *renderer, SDL_Texture *texture, const SDL_Rect *src,
			  const SDL_Rect *dst);
	void (*RenderPresent)(SDL_Renderer *renderer);
	int (*PollEvent)(SDL_Event *event);
	void (*Delay)(Uint32 ms);
};

/* SDL2's functions, loaded once; NULL with why (n bytes) saying what
 * failed: the library not found, or a function missing from it. */
const struct sdl_api *sdl_api_load(char *why, size_t n);

#endif
