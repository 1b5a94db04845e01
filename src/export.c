/* export.c - machine-readable tables (see export.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "export.h"

char
export_separator(const char *path)
{
	const char *slash = strrchr(path, '/');
	const char *dot = strrchr(slash != NULL ? slash + 1 : path, '.');

	return dot != NULL && strcasecmp(dot, ".csv") == 0 ? ',' : '\t';
}

int
export_open(export_table *t, const char *path, bd_error *err)
{
	t->sep = export_separator(path);
	t->field = 0;
	return atomic_open(&t->af, path, err);
}

void
export_open_stream(export_table *t, FILE *fp, char sep)
{
	memset(t, 0, sizeof *t);
	t->af.fp = fp;
	t->sep = sep;
}

/* Starts the next field of the row. */
static void
next_field(export_table *t)
{
	if (t->field++ > 0)
		fputc(t->sep, t->af.fp);
}

void
export_text(export_table *t, const char *s)
{
	size_t n = s != NULL ? strlen(s) : 0;

	next_field(t);
	if (n == 0)
		return;
	/* Commas need quotes only between commas. */
	if (strpbrk(s, t->sep == ',' ? ",\"\t\r\n" : "\"\t\r\n") == NULL &&
	    s[0] != ' ' && s[n - 1] != ' ') {
		fputs(s, t->af.fp);
		return;
	}
	fputc('"', t->af.fp);
	for (; *s; s++) {
		if (*s == '"')
			fputc('"', t->af.fp);
		fputc(*s, t->af.fp);
	}
	fputc('"', t->af.fp);
}

void
export_num(export_table *t, double v)
{
	next_field(t);
	if (isfinite(v))
		fprintf(t->af.fp, "%.10g", v);
}

void
export_end_row(export_table *t)
{
	fputc('\n', t->af.fp);
	t->field = 0;
}

void
export_header(export_table *t, const char *const *names, int n)
{
	int i;

	for (i = 0; i < n; i++)
		export_text(t, names[i]);
	export_end_row(t);
}

int
export_commit(export_table *t, bd_error *err)
{
	return atomic_commit(&t->af, err);
}

void
export_abort(export_table *t)
{
	atomic_abort(&t->af);
}
