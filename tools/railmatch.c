/* railmatch: placeholder until its issue lands. */
#include <stdio.h>

#include "cli.h"

int
main(int argc, char **argv)
{
	(void)argc;
	(void)argv;
	cli_init("railmatch");
	cli_warn(NULL, "not implemented yet");
	return 1;
}
