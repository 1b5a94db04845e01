/* sessionfile.h - save session: a script that replays a session.
 *
 * A session is a script FILE with a model file for each model beside it,
 * FILE.NAME.GEN.model.  The script loads the model files, then the data,
 * and sets the J_i* and the settings of options_session (options.h), and
 * the current model.  Saved in the current folder, it names the files in
 * that folder relative to it, so that the folder can be moved or shared
 * and replayed from there; saved elsewhere, its paths are absolute and
 * it replays from anywhere (load session FILE or biodyn FILE). */
#ifndef BIODYN_SESSIONFILE_H
#define BIODYN_SESSIONFILE_H

#include "session.h"

/* Writes the session s to the script at path and its model files.  The
 * generation GEN grows with each save, so the new model files never
 * replace the ones the old script loads: they are created first, then
 * the script is renamed over the old one (the one moment the old session
 * becomes the new), and only then are the old script's model files
 * removed.  A failure at any point before leaves the old script and its
 * model files as they were, byte for byte, and no temporary file; of two
 * saves of one session at once, the script renamed last wins and loads
 * its own model files.  A lock on the folder keeps two saves from
 * removing each other's files.  Returns CMD_OK, or reports the error
 * through cmd_error and returns CMD_FAIL; s is not changed. */
int sessionfile_save(session *s, const char *path);

/* Takes a shared lock on the folder of the session script at path, for
 * as long as it is replayed (load session): saves take it exclusively,
 * so a load sees one whole generation, old or new, never a script whose
 * model files a save has just removed.  Waits for a save under way (a
 * save is short); Ctrl-C ends the wait, and the load goes on without
 * the lock.  A save from this process into that
 * folder (a script that saves itself) drops the lock.  Returns a
 * descriptor for sessionfile_read_unlock, or -1 without a lock. */
int sessionfile_read_lock(const char *path);

/* Releases the lock of sessionfile_read_lock (nothing for -1). */
void sessionfile_read_unlock(int fd);

#endif
