/*
 * What the end of a program must run (private to librail and its tools,
 * not installed): the store's group commit, registered by the store when
 * it first has something to write or to flush to the disk, and run by
 * the tools' exit (tools/cli.c, cli_finish).  A tool that never stores
 * then links no store and no HDF5 for it, and starts faster (issue 22);
 * one that stores cannot end without the commit.
 */
#ifndef RAIL_FINISH_H
#define RAIL_FINISH_H

/*
 * fn is to be run by rail_finish (once, however often it is given).
 * Never fails: a registration beyond the room there is makes rail_finish
 * fail instead.
 */
void rail_at_finish(int (*fn)(void));
/*
 * Each registered function, in the order given, each run to the end even
 * when one before failed; then the registrations are forgotten.  0, or
 * -1 with the first failure's message.
 */
int rail_finish(void);

#endif
