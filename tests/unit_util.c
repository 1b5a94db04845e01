/* unit_util.c - strict number parsing, word splitting, atomic writes. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "tap.h"
#include "util.h"

int
main(void)
{
	double v = 0;
	long n = 0;
	char line[] = "  K2[x,z]  1.5e3\tfree # comment";
	char *w[8];
	atomic_file af;
	bd_error err;
	char path[] = "/tmp/biodyn-unit-XXXXXX";
	int fd;
	FILE *fp;
	char buf[64] = "";

	tap_ok(util_parse_double("1.5e3", &v) == BD_OK && v == 1500.0,
	    "parse 1.5e3");
	tap_ok(util_parse_double("-0.25", &v) == BD_OK && v == -0.25,
	    "parse -0.25");
	tap_ok(util_parse_double("1e999", &v) == BD_ERR_RANGE, "refuse 1e999");
	tap_ok(util_parse_double("nan", &v) == BD_ERR_PARSE, "refuse nan");
	tap_ok(util_parse_double("inf", &v) == BD_ERR_PARSE, "refuse inf");
	tap_ok(util_parse_double("0x10", &v) == BD_ERR_PARSE, "refuse 0x10");
	tap_ok(util_parse_double("", &v) == BD_ERR_PARSE, "refuse empty");
	tap_ok(util_parse_double("3abc", &v) == BD_ERR_PARSE, "refuse 3abc");
	tap_ok(util_parse_long("42", 0, 100, &n) == BD_OK && n == 42,
	    "parse 42");
	tap_ok(util_parse_long("420", 0, 100, &n) == BD_ERR_RANGE,
	    "refuse 420 outside [0,100]");

	tap_ok(util_split(line, w, 8, 0) == 3 && strcmp(w[0], "K2[x,z]") == 0
	    && strcmp(w[2], "free") == 0, "split stops at a comment");

	fd = mkstemp(path);
	write(fd, "old\n", 4);
	close(fd);
	tap_ok(atomic_open(&af, path, &err) == BD_OK, "atomic_open");
	fputs("new\n", af.fp);
	atomic_abort(&af);
	fp = fopen(path, "r");
	fgets(buf, sizeof buf, fp);
	fclose(fp);
	tap_ok(strcmp(buf, "old\n") == 0, "abort leaves the old file");
	tap_ok(atomic_open(&af, path, &err) == BD_OK, "atomic_open again");
	fputs("new\n", af.fp);
	tap_ok(atomic_commit(&af, &err) == BD_OK, "atomic_commit");
	fp = fopen(path, "r");
	fgets(buf, sizeof buf, fp);
	fclose(fp);
	tap_ok(strcmp(buf, "new\n") == 0, "commit replaces the file");
	unlink(path);
	tap_ok(atomic_open(&af, "/nonexistent-dir/x", &err) == BD_ERR_IO &&
	    strstr(err.msg, "/nonexistent-dir/x") != NULL,
	    "unwritable directory is an error naming the path");
	return tap_done();
}
