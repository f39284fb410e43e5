/* The preview window: `sewerrt view [SCENE]`, or `sewerrt --preview`
 * (docs/preview.md). */
#ifndef SEWERRT_CLI_PREVIEW_H
#define SEWERRT_CLI_PREVIEW_H

#include "options.h"

/* Shows scene (loaded, not yet committed) through cam with settings st,
 * the command line applied, until the window is closed. The exit status:
 * 0 closed, 1 no window could be opened (no display: said, with SDL's
 * reason), the scene could not be committed, or the folder for saved
 * views is missing. */
int preview_main(const struct options *o, struct srt_scene *scene,
		 const struct srt_camera_desc *cam, const struct srt_render_settings *st);

#endif
