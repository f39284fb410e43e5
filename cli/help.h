/* The program's --help (help.c). */
#ifndef SEWERRT_CLI_HELP_H
#define SEWERRT_CLI_HELP_H

#include <stddef.h>

/* Prints the usage: the fixed options, the camera models, and each of the
 * nparam_options camera-model options (as options.c collected them from
 * the registry) with the models that take it. */
void cli_print_help(char (*param_options)[48], size_t nparam_options);

#endif
