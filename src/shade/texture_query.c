/* What the renderer asks of a texture beyond its look-up (shade/texture.h). */
#include "shade/texture_impl.h"

enum srt_texture_filter texture_filter(const struct texture *tx)
{
	return tx->filter;
}
