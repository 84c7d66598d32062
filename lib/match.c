/* match.c: placeholder until its issue lands. */
typedef int rail_placeholder_match;
