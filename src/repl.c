/* repl.c - the interactive loop, over GNU readline.
 *
 * Readline is used behind a few small functions: line_read, history_load,
 * history_save and the completion hook.  The history file is
 * $BIODYN_HISTORY when set (empty: no history), else
 * $XDG_STATE_HOME/biodyn/history when XDG_STATE_HOME is set, else
 * ~/.biodyn_history.  It keeps the last HISTORY_MAX lines. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include <readline/history.h>
#include <readline/readline.h>

#include "cmd.h"
#include "cmd_undo.h"
#include "dataset.h"
#include "extend.h"
#include "frontend.h"
#include "options.h"
#include "util.h"

#define HISTORY_MAX 1000

static session *repl_session;

/* ------------------------------------------------------------ history */

/* Returns the history file path (malloc'd), or NULL for no history. */
static char *
history_path(void)
{
	const char *env = getenv("BIODYN_HISTORY"), *base;
	char *p;
	size_t n;

	if (env != NULL)
		return *env ? strdup(env) : NULL;
	base = getenv("XDG_STATE_HOME");
	if (base != NULL && *base == '/') {
		n = strlen(base) + sizeof "/biodyn/history";
		if ((p = malloc(n)) == NULL)
			return NULL;
		snprintf(p, n, "%s/biodyn", base);
		mkdir(base, 0700);
		mkdir(p, 0700);
		snprintf(p, n, "%s/biodyn/history", base);
		return p;
	}
	base = getenv("HOME");
	if (base == NULL || *base == '\0')
		return NULL;
	n = strlen(base) + sizeof "/.biodyn_history";
	if ((p = malloc(n)) == NULL)
		return NULL;
	snprintf(p, n, "%s/.biodyn_history", base);
	return p;
}

/* Reads the lines of path into a malloc'd array (*n entries, last
 * HISTORY_MAX kept).  A missing file gives no lines.  A line that is not
 * text (a NUL byte) or longer than UTIL_LINE_MAX is skipped, and the
 * lines after it are read.  Sets *whole to 0, with a message in err, when
 * the file could not be read to its end (a read error, no memory): the
 * caller must then not rewrite it from these lines.  Sets *bad to the
 * number of lines skipped and *first_bad to the first of them. */
static char **
history_read_file(const char *path, int *n, int *whole, long *bad,
    long *first_bad, bd_error *err)
{
	char **v, *line = NULL;
	size_t cap = 0, len;
	long lineno = 0;
	int st, c;
	FILE *fp;

	*n = 0;
	*whole = 1;
	*bad = *first_bad = 0;
	v = calloc(HISTORY_MAX, sizeof *v);
	if (v == NULL || (fp = fopen(path, "r")) == NULL) {
		if (v == NULL || errno != ENOENT) {
			*whole = 0;
			bd_fail(err, v == NULL ? BD_ERR_NOMEM : BD_ERR_IO,
			    "%s: %s", path, strerror(v == NULL ? ENOMEM : errno));
		}
		return v;
	}
	for (;;) {
		len = 0;
		while ((st = util_readline(fp, &line, &cap, &len)) ==
		    BD_ERR_INTERRUPTED)
			;
		if (st == 0)
			break;
		lineno++;
		if (st == BD_ERR_RANGE) {
			/* The rest of the long line, to its end. */
			while ((c = getc(fp)) != EOF && c != '\n')
				;
			if (c == EOF && ferror(fp))
				st = BD_ERR_IO;
		}
		if (st < 0 && st != BD_ERR_RANGE) {
			*whole = 0;
			util_read_fail(err, st, path, lineno);
			break;
		}
		if (st < 0 || memchr(line, '\0', len) != NULL) {
			if ((*bad)++ == 0)
				*first_bad = lineno;
			continue;
		}
		util_chomp(line);
		if (*line == '\0')
			continue;
		if (*n == HISTORY_MAX) {
			free(v[0]);
			memmove(v, v + 1, (HISTORY_MAX - 1) * sizeof *v);
			(*n)--;
		}
		if ((v[*n] = strdup(line)) != NULL)
			(*n)++;
	}
	free(line);
	fclose(fp);
	return v;
}

static void
history_free_lines(char **v, int n)
{
	while (n-- > 0)
		free(v[n]);
	free(v);
}

/* Loads the history file into readline's list, and says which lines
 * it skipped or why it could not read the file to its end. */
static void
history_load(const char *path)
{
	bd_error err;
	char **v;
	int n, i, whole;
	long bad, first_bad;

	stifle_history(HISTORY_MAX);
	if (path == NULL)
		return;
	v = history_read_file(path, &n, &whole, &bad, &first_bad, &err);
	if (bad > 0)
		fprintf(stderr, "biodyn: %s:%ld: %ld history line%s skipped "
		    "(a NUL byte or over %ld MiB); dropped when the history "
		    "is saved\n", path, first_bad, bad, bad == 1 ? "" : "s",
		    UTIL_LINE_MAX >> 20);
	if (!whole)
		fprintf(stderr, "biodyn: history: %s; the file will be kept "
		    "as it is\n", err.msg);
	for (i = 0; i < n; i++)
		add_history(v[i]);
	history_free_lines(v, n);
}

/* Appends this session's lines (the last `added` entries) to the
 * file as it is now, so that two sessions do not lose each other's lines,
 * keeps the last HISTORY_MAX lines, and writes the file atomically.  A
 * file that cannot be read to its end is left as it is. */
static void
history_save(const char *path, int added)
{
	HIST_ENTRY **h = history_list();
	atomic_file af;
	bd_error err;
	char **v;
	int n, i, first, whole;
	long bad, first_bad;

	if (path == NULL || h == NULL || added == 0)
		return;
	v = history_read_file(path, &n, &whole, &bad, &first_bad, &err);
	if (!whole || atomic_open(&af, path, &err) != BD_OK) {
		fprintf(stderr, "biodyn: history not saved: %s\n", err.msg);
		history_free_lines(v, n);
		return;
	}
	/* The in-memory list may have dropped old entries (stifled). */
	first = history_length - added;
	if (first < 0)
		first = 0;
	i = n + (history_length - first) - HISTORY_MAX;
	for (i = i > 0 ? i : 0; i < n; i++)
		fprintf(af.fp, "%s\n", v[i]);
	for (i = first; i < history_length; i++)
		fprintf(af.fp, "%s\n", h[i]->line);
	if (atomic_commit(&af, &err) != BD_OK)
		fprintf(stderr, "biodyn: history not saved: %s\n", err.msg);
	history_free_lines(v, n);
}

/* --------------------------------------------------------- completion */

static const char *const sel_groups[] = { "K", "C", "diag", "offdiag",
	"all", "masses", "free", "frozen", NULL };

/* The candidates of one completion, built in full and handed out by
 * gen_list. */
static struct {
	char **v;
	int n, cap;
} cand;

static void
cand_clear(void)
{
	while (cand.n > 0)
		free(cand.v[--cand.n]);
}

static void
cand_add(const char *text, const char *word)
{
	char **g;
	int i;

	if (strncmp(word, text, strlen(text)) != 0)
		return;
	for (i = 0; i < cand.n; i++)
		if (strcmp(cand.v[i], word) == 0)
			return;
	if (cand.n == cand.cap) {
		g = realloc(cand.v, (size_t)(cand.cap * 2 + 16) * sizeof *g);
		if (g == NULL)
			return;
		cand.v = g;
		cand.cap = cand.cap * 2 + 16;
	}
	if ((cand.v[cand.n] = strdup(word)) != NULL)
		cand.n++;
}

static void
cand_add_list(const char *text, const char *const *list)
{
	for (; list != NULL && *list != NULL; list++)
		cand_add(text, *list);
}

/* The key=value options of c, offered as "key=": for fit, ga and
 * refine (the commands with their keys that change models) also the
 * range= and sets= they take before their options. */
static void
cand_add_options(const char *text, const cmd *c)
{
	static const char *const fitting[] = { "range=", "sets=", NULL };
	const char *const *k;
	char buf[64];

	for (k = c->options; k != NULL && *k != NULL; k++) {
		snprintf(buf, sizeof buf, "%s=", *k);
		cand_add(text, buf);
	}
	if ((c->options == options_fit_keys || c->options == options_ga_keys ||
	    c->options == options_refine_keys) &&
	    (c->flags & CMD_CHANGES_MODELS))
		cand_add_list(text, fitting);
}

/* One item of a comma-separated value (sets=a,b kinds=rotation,...):
 * word after what text has up to its last comma. */
static void
cand_add_item(const char *text, const char *word)
{
	const char *comma = strrchr(text, ',');
	char buf[256];

	if (comma == NULL) {
		cand_add(text, word);
		return;
	}
	snprintf(buf, sizeof buf, "%.*s%s", (int)(comma + 1 - text), text,
	    word);
	cand_add(text, buf);
}

/* The names of the session's models. */
static void
cand_add_models(const char *text)
{
	int i;

	for (i = 0; i < repl_session->nmodels; i++)
		cand_add(text, repl_session->models[i]->name);
}

static void
cand_add_channels(const char *text)
{
	int ch;

	for (ch = 0; ch < CH_COUNT; ch++)
		cand_add(text, channel_name(ch));
}

/* Values of an option after "key=": models, channels, data sets
 * (sets=), diagnose's kinds (kinds=) and the words some options take. */
static void
cand_add_values(const char *text, const char *key)
{
	static const char *const logs[] = { "x", "y", "xy", "none", NULL };
	static const char *const losses[] = { "none", "huber", "cauchy",
	    NULL };
	static const char *const yranges[] = { "auto", NULL };
	int i;

	if (strcmp(key, "model=") == 0)
		cand_add_models(text);
	else if (strcmp(key, "channel=") == 0)
		cand_add_channels(text);
	else if (strcmp(key, "log=") == 0)
		cand_add_list(text, logs);
	else if (strcmp(key, "loss=") == 0)
		cand_add_list(text, losses);
	else if (strcmp(key, "yrange=") == 0)
		cand_add_list(text, yranges);
	else if (strcmp(key, "sets=") == 0) {
		if (strchr(text, ',') == NULL)
			cand_add(text, "all");
		for (i = 0; i < repl_session->nsets; i++)
			cand_add_item(text, repl_session->sets[i]->name);
	} else if (strcmp(key, "kinds=") == 0)
		for (i = 0; i < EXT_COUNT; i++)
			cand_add_item(text, extend_kind_name(i));
}

/* Parameter names of the current model.  Entries of a matrix are offered
 * once the word has a '[' (K2[x, gives K2[x,x] K2[x,y] K2[x,z]); before
 * that the matrix names K1 ... C6 stand for them. */
static void
cand_add_params(const char *text)
{
	const model *m = S_MODEL(repl_session);
	char buf[64];
	int i;

	cand_add_list(text, sel_groups);
	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];

		model_param_name(m, i, buf, sizeof buf);
		if (p->kind == PAR_K || p->kind == PAR_C) {
			char *br = strchr(buf, '[');
			size_t mlen = (size_t)(br - buf);

			/* Offer "K2" alone until the word reads "K2". */
			*br = '\0';
			if (strlen(text) >= mlen &&
			    strncmp(text, buf, mlen) == 0) {
				cand_add(text, buf);
				*br = '[';
			}
		}
		cand_add(text, buf);
	}
}

static char *
gen_list(const char *text, int state)
{
	static int i;

	(void)text;
	if (state == 0)
		i = 0;
	return i < cand.n ? strdup(cand.v[i++]) : NULL;
}

/* Splits the first `end` characters of the line into words (at most
 * max); returns their number. */
static int
words_before(const char *line, int end, char **w, int max)
{
	int n = 0, i = 0, j;

	while (i < end && n < max) {
		while (i < end && (line[i] == ' ' || line[i] == '\t'))
			i++;
		if (i >= end)
			break;
		j = i;
		while (j < end && line[j] != ' ' && line[j] != '\t')
			j++;
		w[n++] = strndup(line + i, (size_t)(j - i));
		i = j;
	}
	return n;
}

/* Is this word position one that takes a file name?  kind is what the
 * command's table says of it. */
static int
wants_file(int nw, char **w, const char *text, int after_eq,
    enum cmd_arg kind)
{
	if (strchr(text, '/') != NULL || text[0] == '~' || text[0] == '.')
		return 1;
	if (after_eq)
		return 0;
	if (nw >= 2 && strcmp(w[nw - 1], "to") == 0)
		return 1;
	return kind == ARG_FILE;
}

/* readline's completion hook: commands, sub-words, the key= options and
 * words of each command (from the command table), values of some
 * options, parameter names and selector groups, model and channel
 * names, file names. */
static char **
complete(const char *text, int start, int end)
{
	char *w[64];
	const cmd *c;
	enum cmd_arg kind;
	int nw, pos = 0, after_eq;
	char **r = NULL;

	(void)end;
	rl_attempted_completion_over = 1;
	rl_completion_suppress_append = 0;
	after_eq = start > 0 && rl_line_buffer[start - 1] == '=';
	/* "key=VALUE": the break at '=' leaves "key=" as the last word. */
	nw = words_before(rl_line_buffer, start, w, 64);
	if (after_eq && nw > 0) {
		char *eq = strrchr(w[nw - 1], '=');

		if (eq != NULL)
			eq[1] = '\0';
	}
	cand_clear();
	c = nw > 0 ? cmd_find(w[0]) : NULL;
	kind = c != NULL ? cmd_arg_kind(c, nw, w) : ARG_NONE;
	if (wants_file(nw, w, text, after_eq, kind)) {
		r = rl_completion_matches(text, rl_filename_completion_function);
		goto out;
	}
	if (after_eq) {
		if (nw > 0)
			cand_add_values(text, w[nw - 1]);
	} else if (nw == 0) {
		while ((c = cmd_next(&pos)) != NULL)
			cand_add(text, c->name);
	} else if (c != NULL) {
		if (nw == 1 && c->subwords != NULL)
			cand_add_list(text, c->subwords);
		if (nw > 1 || c->subwords == NULL) {
			cand_add_options(text, c);
			cand_add_list(text, c->words);
		}
		if (kind == ARG_SELECTOR)
			cand_add_params(text);
		else if (kind == ARG_MODEL)
			cand_add_models(text);
		else if (kind == ARG_COMMAND)
			while ((c = cmd_next(&pos)) != NULL)
				cand_add(text, c->name);
		else if (kind == ARG_CHANNEL)
			cand_add_channels(text);
	}
	if (cand.n == 1 && cand.v[0][strlen(cand.v[0]) - 1] == '=')
		rl_completion_suppress_append = 1;
	if (cand.n > 0)
		r = rl_completion_matches(text, gen_list);
out:
	while (nw > 0)
		free(w[--nw]);
	return r;
}

/* ------------------------------------------------------------ signals */

/* Called by readline when a read is interrupted by a signal: Ctrl-C at
 * the prompt drops the line being typed and shows a fresh prompt. */
static int
on_signal_event(void)
{
	if (!session_interrupted)
		return 0;
	session_interrupted = 0;
	rl_replace_line("", 0);
	rl_crlf();
	rl_on_new_line();
	rl_redisplay();
	return 0;
}

/* --------------------------------------------------------------- loop */

static void
line_setup(void)
{
	static char breaks[] = " \t\n\"=";
	static char quotes[] = "\"";

	rl_readline_name = "biodyn";
	rl_attempted_completion_function = complete;
	rl_completer_word_break_characters = breaks;
	rl_completer_quote_characters = quotes;
	rl_filename_quote_characters = breaks;
	/* Our SIGINT handler only sets a flag; the event hook redraws. */
	rl_catch_signals = 0;
	rl_signal_event_hook = on_signal_event;
}

/* Reads one line at the prompt; NULL at end of input (Ctrl-D). */
static char *
line_read(const char *prompt)
{
	return readline(prompt);
}

/* A line typed at a question that answers neither yes nor no: it was
 * typed ahead as a command, so it runs after the question (as no). */
static char *pending;

int
frontend_confirm(session *s, const char *question)
{
	char *line, *w, *end;
	int yes;

	if (!s->interactive)
		return 0;
	if ((line = line_read(question)) == NULL) {
		putchar('\n');
		return -1;
	}
	w = line + strspn(line, " \t");
	for (end = w + strlen(w); end > w && (end[-1] == ' ' ||
	    end[-1] == '\t'); end--)
		;
	*end = '\0';
	yes = strcasecmp(w, "y") == 0 || strcasecmp(w, "yes") == 0;
	if (yes || *w == '\0' || strcasecmp(w, "n") == 0 ||
	    strcasecmp(w, "no") == 0) {
		free(line);
		return yes;
	}
	printf("biodyn: '%s' is not y or n: taken as no; it runs next, as a "
	    "command\n", w);
	memmove(line, w, strlen(w) + 1);
	free(pending);
	pending = line;
	return 0;
}

int
frontend_repl(session *s)
{
	char *line, *path;
	int added = 0;
	HIST_ENTRY *last;

	repl_session = s;
	line_setup();
	path = history_path();
	history_load(path);
	printf("biodyn: type 'help' for commands, Ctrl-D to quit.\n");
	while (!s->quit) {
		line = pending != NULL ? pending : line_read("biodyn> ");
		pending = NULL;
		if (line == NULL) {
			if (cmd_undo_may_quit(s, 1))
				break;
			continue;
		}
		last = history_length > 0 ? history_get(history_base +
		    history_length - 1) : NULL;
		if (*line && (last == NULL || strcmp(last->line, line) != 0)) {
			add_history(line);
			added++;
		}
		s->line++;
		session_interrupted = 0;
		cmd_run_line(s, line);
		free(line);
	}
	if (!s->quit)
		putchar('\n');
	history_save(path, added);
	free(path);
	cand_clear();
	free(cand.v);
	return 0;
}
