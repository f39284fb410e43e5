/* What a calibration target was made from (srt_scene_target), for callers
 * that describe it (the program's --corners and --target-yaml): its rows
 * and columns cannot be told from its corners alone when one of them is 2
 * (a single line of corners). */
#include "scene/scene_impl.h"

bool srt_scene_target(const struct srt_scene *s, int object, struct srt_target *target)
{
	for (size_t i = s ? s->ntargets : 0; i-- > 0;) {
		if (s->targets[i].object == object) {
			if (target)
				*target = s->targets[i].target;
			return true;
		}
	}
	return false;
}
