/* The scene's environment (srt_scene_set_environment): checked here,
 * looked up by the tracer (shade/environment.h). */
#include <math.h>

#include "core/error.h"
#include "scene/scene_impl.h"

bool srt_scene_set_environment(struct srt_scene *s, const struct srt_environment *env,
			       struct srt_error *err)
{
	if (!s || !env)
		return error_fail(err, SRT_ERR_INVALID, "environment: no scene or environment given");
	size_t n = srt_scene_texture_count(s);
	if (env->texture < 0 || (size_t)env->texture > n)
		return error_fail_field(err, SRT_ERR_INVALID, "texture",
					"no texture %d (the scene has %zu; 0: none)",
					env->texture, n);
	struct srt_vec3 r = env->rotate_deg;
	if (!isfinite(r.x) || !isfinite(r.y) || !isfinite(r.z))
		return error_fail_field(err, SRT_ERR_INVALID, "rotate",
					"must be three finite angles in degrees");
	if (!isfinite(env->intensity) || env->intensity < 0)
		return error_fail_field(err, SRT_ERR_INVALID, "intensity",
					"must be a finite number >= 0, got %g", env->intensity);
	s->environment = *env;
	return true;
}

struct srt_environment srt_scene_environment(const struct srt_scene *s)
{
	return s->environment;
}
