/* cmd_core.c - help, quit, show, models, use, clone, undo, source. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_report.h"
#include "cmd_data.h"
#include "cmd_joint.h"
#include "cmd_undo.h"
#include "options.h"
#include "ties.h"

static int
cmd_help(session *s, int argc, char **argv)
{
	const cmd *c;

	if (argc > 2)
		return cmd_usage(s, cmd_find("help"));
	if (argc == 2) {
		c = cmd_find(argv[1]);
		if (c == NULL)
			return cmd_error(s, "no command '%s' (try 'help')",
			    argv[1]);
		printf("usage: %s\n%s\n", c->usage, c->help);
		if (c->more)
			printf("\n%s\n", c->more);
		return CMD_OK;
	}
	cmd_print_table(stdout);
	return CMD_OK;
}

static int
cmd_quit(session *s, int argc, char **argv)
{
	if (argc != 1)
		return cmd_usage(s, cmd_find("quit"));
	s->quit = cmd_undo_may_quit(s, 0);
	return CMD_OK;
}

static int
cmd_sourcef(session *s, int argc, char **argv)
{
	if (argc != 2)
		return cmd_usage(s, cmd_find("source"));
	return cmd_source(s, argv[1]);
}

static void
show_bounds(const model_param *p)
{
	if (isinf(p->lo) && isinf(p->hi))
		return;
	printf("  [%g, %g]", p->lo, p->hi);
}

/* The mark after a value: '=' tied (ties.h), '*' frozen. */
static char
mark(const model *m, int i)
{
	return ties_find(m, i) >= 0 ? '=' : m->par[i].frozen ? '*' : ' ';
}

/* One matrix of connection i as a labelled grid, 3x3 or over the axes
 * the connection acts along; '*' marks frozen, '=' tied. */
static void
show_matrix(const model *m, int i, int base, char letter)
{
	unsigned off = m->conn[i].off_axes;
	int r, c;

	printf("%c%d %s->%s %s\n", letter, i + 1,
	    model_node_name(m, m->conn[i].from),
	    model_node_name(m, m->conn[i].to),
	    letter == 'K' ? "(N/m)" : "(N s/m)");
	printf("     ");
	for (c = 0; c < 3; c++)
		if (!(off >> c & 1u))
			printf(" %14c", axis_letter[c]);
	printf("\n");
	for (r = 0; r < 3; r++) {
		if (off >> r & 1u)
			continue;
		printf("  %c  ", axis_letter[r]);
		for (c = 0; c < 3; c++) {
			const model_param *p = &m->par[base + 3 * r + c];

			if (!(off >> c & 1u))
				printf(" %13.6g%c", p->value,
				    mark(m, base + 3 * r + c));
		}
		printf("\n");
	}
}

/* One line a tie: "tie K2[x,y] = 0.5*K3[x,y]". */
static void
show_ties(const model *m)
{
	char a[64], e[160];
	int t;

	for (t = 0; t < m->ntie; t++)
		printf("  tie %s = %s\n", model_param_name(m, m->tie[t].target,
		    a, sizeof a), ties_expr(m, t, e, sizeof e));
}

static void
show_params(const model *m)
{
	char name[64];
	int i;

	for (i = 0; i < m->nconn; i++) {
		show_matrix(m, i, m->conn[i].k, 'K');
		show_matrix(m, i, m->conn[i].c, 'C');
	}
	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];

		if (p->kind == PAR_K || p->kind == PAR_C)
			continue;
		printf("%-20s %13.6g%c", model_param_name(m, i, name,
		    sizeof name), p->value, mark(m, i));
		show_bounds(p);
		printf("\n");
	}
	show_ties(m);
	printf(m->ntie > 0 ? "(* frozen, = tied)\n" : "(* frozen)\n");
}

/* "  (along z)" for a connection that acts along some axes alone. */
static const char *
conn_axes_note(const model_conn *c)
{
	static const char *const note[8] = {
		"", "  (along y z)", "  (along x z)", "  (along z)",
		"  (along x y)", "  (along y)", "  (along x)", ""
	};

	return note[c->off_axes & 7u];
}

static void
show_model(const session *s, const model *m)
{
	int i, nfree = 0;

	printf("model %s: %d segments, %d connections, %d parameters\n",
	    m->name, m->nseg, m->nconn, model_param_count(m));
	for (i = 0; i < m->nseg; i++)
		printf("  segment %d %-10s %8.4g kg%s\n", i + 1, m->seg[i].name,
		    m->par[m->seg[i].mass].value, i == m->head ? "  (head)" : "");
	for (i = 0; i < m->nconn; i++) {
		int f, measured = 0;

		for (f = 0; f < m->nforce; f++)
			if (m->force[f] == i)
				measured = 1;
		printf("  connection %d %s -> %s%s%s%s\n", i + 1,
		    model_node_name(m, m->conn[i].from),
		    model_node_name(m, m->conn[i].to),
		    conn_axes_note(&m->conn[i]),
		    m->conn[i].eta >= 0 ? "  (loss factor)" : "",
		    measured ? "  (measured force)" : "");
	}
	for (i = 0; i < CH_COUNT; i++)
		if (m->sensor[i].f >= 0)
			printf("  sensor resonance on %s\n", channel_name(i));
	for (i = 0; i < m->nrot; i++)
		printf("  rotation %d %s  (%s about its joint)\n",
		    m->rot[i].conn + 1, rot_axis_name[m->rot[i].axis],
		    m->seg[m->rot[i].seg].name);
	if (m->sensor_h >= 0)
		printf("  sensor height %.4g m, tilt %s\n",
		    m->par[m->sensor_h].value, m->tilt ? "on" : "off");
	else if (m->tilt)
		printf("  sensor tilt on\n");
	if (m->seatmass >= 0)
		printf("  seat mass %.4g kg (m.seat, moves with the seat)\n",
		    m->par[m->seatmass].value);
	for (i = 0; i < m->np; i++)
		nfree += !m->par[i].frozen;
	printf("  total mass %.4g kg; %d free, %d frozen", model_total_mass(m,
	    NULL), nfree, model_param_count(m) - nfree);
	printf(m->ntie > 0 ? " (%d of them tied)\n" : "\n", m->ntie);
	show_ties(m);
	(void)s;
}

static int
show_selected(session *s, int nw, char **w)
{
	const model *m = S_MODEL(s);
	unsigned char mask[MODEL_MAX_PARAM];
	char name[64];
	int i;

	if (cmd_select(s, nw, w, mask) < 0)
		return CMD_FAIL;
	for (i = 0; i < m->np; i++) {
		const model_param *p = &m->par[i];

		if (!mask[i])
			continue;
		printf("%-20s %13.6g%s %s", model_param_name(m, i, name,
		    sizeof name), p->value, p->kind == PAR_MASS ? " kg" : "",
		    ties_find(m, i) >= 0 ? "tied" : p->frozen ? "frozen" :
		    "free");
		show_bounds(p);
		printf("\n");
	}
	return CMD_OK;
}

static const char *const show_words[] = {
	"model", "params", "data", "free", "frozen", NULL
};

static int
cmd_show(session *s, int argc, char **argv)
{
	if (argc == 1) {
		show_model(s, S_MODEL(s));
		if (s->data)
			printf("data %s: %d frequencies\n",
			    s->data->path ? s->data->path : "", s->data->n);
		else
			printf("no data loaded\n");
		options_put_setting(stdout, s, "constrain", 6);
		printf("# %s\n", options_constrain_note);
		return CMD_OK;
	}
	if (argc == 2 && strcmp(argv[1], "model") == 0) {
		show_model(s, S_MODEL(s));
		return CMD_OK;
	}
	if (argc == 2 && strcmp(argv[1], "params") == 0) {
		show_params(S_MODEL(s));
		return CMD_OK;
	}
	if (argc == 2 && strcmp(argv[1], "data") == 0)
		return cmd_data_show(s);
	if (argc == 2 && strchr(argv[1], '@') != NULL)
		return cmd_joint_show(s, argv[1]);	/* K1[z,z]@a */
	return show_selected(s, argc - 1, argv + 1);
}

static int
cmd_models(session *s, int argc, char **argv)
{
	int i;

	if (argc != 1)
		return cmd_usage(s, cmd_find("models"));
	for (i = 0; i < s->nmodels; i++)
		printf("%c %-20s %d segments, %d connections\n",
		    i == s->cur ? '*' : ' ', s->models[i]->name,
		    s->models[i]->nseg, s->models[i]->nconn);
	return CMD_OK;
}

static int
cmd_use(session *s, int argc, char **argv)
{
	int i;

	if (argc == 3 && strcmp(argv[1], "data") == 0)
		return cmd_data_use(s, argv[2]);
	if (argc != 2)
		return cmd_usage(s, cmd_find("use"));
	i = session_find_model(s, argv[1]);
	if (i < 0)
		return cmd_error(s, "no model '%s' (see 'models')", argv[1]);
	s->cur = i;
	return CMD_OK;
}

static int
cmd_clone(session *s, int argc, char **argv)
{
	int i;

	if (argc != 2)
		return cmd_usage(s, cmd_find("clone"));
	if (!model_name_ok(argv[1]))
		return cmd_error(s, "'%s': a model name has 1 to %d letters, "
		    "digits and _ - + . (not starting with . or -)", argv[1],
		    MODEL_NAME_MAX - 1);
	if (session_find_model(s, argv[1]) >= 0)
		return cmd_error(s, "a model '%s' exists already", argv[1]);
	i = cmd_keep_model(s, S_MODEL(s), argv[1]);
	if (i < 0)
		return CMD_FAIL;
	s->cur = i;
	return CMD_OK;
}

const cmd cmd_table_core[] = {
	{ "help", "help [COMMAND]", "list the commands, or explain one",
	  NULL, cmd_help, NULL, NULL, NULL, CMD_ARG1(ARG_COMMAND), NULL },
	{ "quit", "quit", "end the session (Ctrl-D, exit and q do the same)",
	  NULL, cmd_quit, NULL, NULL, NULL, 0, NULL },
	{ "show", "show [model|params|data|SEL...]", "show the model, its "
	  "matrices, the data, or selected entries",
	  "show params prints each K and C as a 3x3 grid, frozen entries\n"
	  "marked '*'.  show free, show frozen and show SEL... list what a\n"
	  "selector picks, with values, flags and bounds.",
	  cmd_show, show_words, NULL, NULL, CMD_ARGS(ARG_SELECTOR), NULL },
	{ "models", "models", "list the models of the session ('*' current)",
	  NULL, cmd_models, NULL, NULL, NULL, 0, NULL },
	{ "use", "use NAME | use data NAME", "make another model (or data "
	  "set) of the session current",
	  NULL, cmd_use, NULL, NULL, NULL,
	  CMD_CHANGES_MODELS | CMD_ARGS(ARG_MODEL), NULL },
	{ "clone", "clone NAME", "copy the current model under a new name "
	  "and make it current", NULL, cmd_clone, NULL, NULL, NULL,
	  CMD_CHANGES_MODELS, NULL },
	{ "undo", "undo", "put the models back as they were before the last "
	  "command that changed them",
	  "fit, refine, ga, set, freeze, thaw, bound, sensor, load, import,\n"
	  "edit, clone, extend, use and source each leave a snapshot of every\n"
	  "model as it was before them; undo puts the newest back, and again\n"
	  "goes further back (up to 32).  The snapshot holds the 'per' marks\n"
	  "and per-set values (ENTRY@SET) too, so undo takes back per, unper,\n"
	  "set ENTRY@SET and joint fits to the last digit.  The data, settings\n"
	  "and files are not touched.", cmd_undo, NULL, NULL, NULL, 0, NULL },
	{ "source", "source FILE", "run the commands of a script in this "
	  "session (load session FILE is the same)",
	  "The lines run as in batch mode: an error names FILE:LINE and\n"
	  "stops the script (not the session) unless biodyn runs with\n"
	  "--keep-going; quit ends the script.  A script from 'save session'\n"
	  "brings back its models, parameters, data and settings; a model\n"
	  "with changes not saved is kept under a new name.  undo takes back\n"
	  "the whole script.", cmd_sourcef, NULL, NULL, NULL,
	  CMD_CHANGES_MODELS | CMD_ARG1(ARG_FILE), NULL },
	{ NULL }
};
