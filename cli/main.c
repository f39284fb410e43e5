/* sewerrt, the program: parse the arguments, then render one image
 * (render.c) or a dataset (dataset.c). Exit status 0 on success, 1 on bad
 * input or a failed render or write, 2 on bad usage. */
#include <stdio.h>

#include "dataset.h"
#include "options.h"
#include "render.h"
#include "sewerrt/sewerrt.h"

int main(int argc, char **argv)
{
	struct options o;
	int rc = options_parse(argc, argv, &o);
	if (rc)
		return rc == 1 ? 0 : 2;
	if (o.dataset)
		return dataset_main(&o, NULL);
	return render_main(&o, NULL);
}
