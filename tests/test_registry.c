/* The camera-model registry, and that everything else agrees with it: the
 * docs (each model's parameter table in docs/cameras.md and the key list in
 * docs/scene-format.md are the registry's own, regenerated here and
 * compared), --help, and the command line, which refuses every option a
 * model does not take. SEWERRT_UPDATE_DOCS=1 rewrites the doc tables. */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

#include "camera/camera.h"
#include "camera/model.h"
#include "test.h"

#define DOC_MAX (256 * 1024)

static char *read_text(const char *path)
{
	FILE *f = fopen(path, "rb");
	if (!f)
		return NULL;
	char *buf = malloc(DOC_MAX);
	size_t n = buf ? fread(buf, 1, DOC_MAX - 1, f) : 0;
	fclose(f);
	if (buf)
		buf[n] = '\0';
	return buf;
}

struct text {
	char buf[32 * 1024];
	size_t len;
};

static void add(struct text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void add(struct text *t, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(t->buf + t->len, sizeof t->buf - t->len, fmt, ap);
	va_end(ap);
	if (n > 0)
		t->len += (size_t)n < sizeof t->buf - t->len ? (size_t)n : sizeof t->buf - t->len - 1;
}

static void range_text(const struct srt_camera_param *p, char *buf, size_t n)
{
	if (p->type == SRT_PARAM_CHOICE) {
		size_t len = 0;
		buf[0] = '\0';
		for (int c = 0; c < p->nchoices; c++)
			len += (size_t)snprintf(buf + len, n - len, "%s`%s`", c ? ", " : "",
						p->choices[c]);
		return;
	}
	bool lo = isfinite(p->min), hi = isfinite(p->max);
	if (lo && hi)
		snprintf(buf, n, "%c%g, %g%c", p->min_open ? '(' : '[', p->min, p->max,
			 p->max_open ? ')' : ']');
	else if (lo)
		snprintf(buf, n, "%s %g", p->min_open ? ">" : "≥", p->min);
	else
		snprintf(buf, n, "any");
}

static void default_text(const struct srt_camera_param *p, char *buf, size_t n)
{
	if (p->def_doc)
		snprintf(buf, n, "%s", p->def_doc);
	else if (p->type == SRT_PARAM_CHOICE)
		snprintf(buf, n, "`%s`", p->choices[(int)p->def]);
	else if (p->type == SRT_PARAM_LIST)
		snprintf(buf, n, "none");
	else
		snprintf(buf, n, "%g", p->def);
}

/* A model's parameters as docs/cameras.md shows them. */
static void model_table(const struct camera_model *m, struct text *t)
{
	add(t, "| key | type | range | default | meaning |\n|---|---|---|---|---|\n");
	for (int i = 0; i < m->nparams; i++) {
		const struct srt_camera_param *p = &m->params[i];
		char range[160], def[160];
		range_text(p, range, sizeof range);
		if (p->zero_default) /* 0 is the default's, not a value to write */
			snprintf(range + strlen(range), sizeof range - strlen(range), ", not 0 written out");
		default_text(p, def, sizeof def);
		const char *type = p->type == SRT_PARAM_CHOICE ? "name"
				   : p->type == SRT_PARAM_LIST ? "numbers"
							       : "number";
		if (p->group)
			add(t, "| `%s.%s` | %s | %s | %s | %s |\n", p->group, p->key, type, range,
			    def, p->doc);
		else
			add(t, "| `%s` | %s | %s | %s | %s |\n", p->key, type, range, def, p->doc);
	}
	for (int x = 0; x < m->nexclusive; x++)
		add(t, "\n`%s` and `%s` are not given together.\n", m->exclusive[x][0],
		    m->exclusive[x][1]);
}

/* Every top-level key and the models that take it (docs/scene-format.md). */
static void keys_table(struct text *t)
{
	const char *seen[128];
	size_t nseen = 0;
	add(t, "| key | models |\n|---|---|\n");
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		for (int i = 0; i < camera_models[k]->nparams; i++) {
			const struct srt_camera_param *p = &camera_models[k]->params[i];
			const char *top = p->group ? p->group : p->key;
			size_t j = 0;
			while (j < nseen && strcmp(seen[j], top))
				j++;
			if (j < nseen)
				continue;
			seen[nseen++] = top;
			add(t, "| `%s` |", top);
			int count = 0;
			/* by the top-level key alone: a model may take a group
			 * without its first member (scaramuzza's intrinsics are
			 * cx, cy) */
			for (int m = 0; m < SRT_CAMERA_KIND_COUNT; m++)
				for (int q = 0; q < camera_models[m]->nparams; q++) {
					const struct srt_camera_param *r = &camera_models[m]->params[q];
					if (!strcmp(r->group ? r->group : r->key, top)) {
						add(t, "%s `%s`", count++ ? "," : "",
						    camera_models[m]->name);
						break;
					}
				}
			add(t, " |\n");
		}
	}
}

/* Compares (or, SEWERRT_UPDATE_DOCS, replaces) the text between
 * "<!-- registry:NAME -->\n" and "<!-- /registry -->" in doc. */
static bool doc_block(char *doc, const char *name, const struct text *want,
		      bool *changed)
{
	char open[96];
	snprintf(open, sizeof open, "<!-- registry:%s -->\n", name);
	char *a = strstr(doc, open);
	char *b = a ? strstr(a, "<!-- /registry -->") : NULL;
	if (!a || !b) {
		fprintf(stderr, "    no block %s", open);
		return false;
	}
	a += strlen(open);
	char *next = strstr(a, "<!-- registry:");
	if (next && next < b) {
		fprintf(stderr, "    the block %s has no end before the next one\n", name);
		return false;
	}
	size_t have = (size_t)(b - a);
	if (have == want->len && !memcmp(a, want->buf, have))
		return true;
	if (getenv("SEWERRT_UPDATE_DOCS") && strlen(doc) - have + want->len < DOC_MAX) {
		memmove(a + want->len, b, strlen(b) + 1);
		memcpy(a, want->buf, want->len);
		*changed = true;
		return true;
	}
	fprintf(stderr, "    the %s block differs from the registry (SEWERRT_UPDATE_DOCS=1 "
			"make test-fast regenerates it); the registry says:\n%s", name, want->buf);
	return false;
}

static void write_doc(const char *path, const char *doc)
{
	FILE *f = fopen(path, "wb");
	if (f) {
		fputs(doc, f);
		fclose(f);
	}
}

static void every_model_has_its_table_in_cameras_md(void)
{
	char *doc = read_text("docs/cameras.md");
	if (!CHECK(doc != NULL))
		return;
	bool changed = false;
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		static struct text t;
		t.len = 0;
		model_table(camera_models[k], &t);
		CHECK(doc_block(doc, camera_models[k]->name, &t, &changed));
	}
	if (changed)
		write_doc("docs/cameras.md", doc);
	free(doc);
}

static void scene_format_lists_every_model_and_key(void)
{
	char *doc = read_text("docs/scene-format.md");
	if (!CHECK(doc != NULL))
		return;
	static struct text t;
	t.len = 0;
	keys_table(&t);
	bool changed = false;
	CHECK(doc_block(doc, "keys", &t, &changed));
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		char quoted[64];
		snprintf(quoted, sizeof quoted, "`\"%s\"`", camera_models[k]->name);
		if (!CHECK(strstr(doc, quoted) != NULL))
			fprintf(stderr, "    docs/scene-format.md never names %s\n", quoted);
	}
	if (changed)
		write_doc("docs/scene-format.md", doc);
	free(doc);
}

/* The command's whole output and its exit status. */
static int run(const char *args, char *out, size_t size)
{
	char cmd[1024];
	snprintf(cmd, sizeof cmd, "%s %s 2>&1", test_bin(), args);
	FILE *p = popen(cmd, "r");
	if (!p)
		return -1;
	size_t n = fread(out, 1, size - 1, p);
	out[n] = '\0';
	int st = pclose(p);
	return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void option_of(const struct srt_camera_param *p, char *buf, size_t n)
{
	snprintf(buf, n, "--%s", p->group ? p->group : p->key);
	for (char *c = buf; *c; c++)
		if (*c == '_')
			*c = '-';
}

/* s holds word as a whole word (not "ucm" inside "eucm"). */
static bool has_word(const char *s, const char *word)
{
	size_t n = strlen(word);
	for (const char *p = strstr(s, word); p; p = strstr(p + 1, word)) {
		bool before = p == s || !(isalnum((unsigned char)p[-1]) || p[-1] == '_' || p[-1] == '-');
		bool after = !(isalnum((unsigned char)p[n]) || p[n] == '_' || p[n] == '-');
		if (before && after)
			return true;
	}
	return false;
}

static void help_lists_every_model_and_option(void)
{
	static char out[64 * 1024];
	CHECK(run("--help", out, sizeof out) == 0);
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		const struct camera_model *m = camera_models[k];
		if (!CHECK(has_word(out, m->name)))
			fprintf(stderr, "    --help lacks the model %s\n", m->name);
		for (const char *const *a = m->aliases; a && *a; a++)
			CHECK(has_word(out, *a));
		for (int i = 0; i < m->nparams; i++) {
			char opt[64];
			option_of(&m->params[i], opt, sizeof opt);
			/* the option's lines: "--opt FORM  doc" then "(models)";
			 * one of them names this model */
			bool listed = false;
			for (const char *p = strstr(out, opt); p && !listed; p = strstr(p + 1, opt)) {
				char next = p[strlen(opt)];
				if (next != ' ')
					continue;
				/* the next line holds "(model, model, ...)" */
				const char *eol = strchr(p, '\n');
				const char *end = eol ? strchr(eol + 1, '\n') : NULL;
				if (!eol || !end)
					continue;
				char models[512];
				snprintf(models, sizeof models, "%.*s", (int)(end - eol - 1), eol + 1);
				listed = has_word(models, m->name);
			}
			if (!CHECK(listed))
				fprintf(stderr, "    --help does not list %s for %s\n", opt, m->name);
		}
	}
}

/* Each model against each option of every other model: exit 2, the
 * message naming the option and the model. */
static void every_option_is_refused_for_a_model_that_does_not_take_it(void)
{
	static char out[8192];
	int tried = 0;
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		const struct camera_model *m = camera_models[k];
		for (int o = 0; o < SRT_CAMERA_KIND_COUNT; o++) {
			for (int i = 0; i < camera_models[o]->nparams; i++) {
				const struct srt_camera_param *p = &camera_models[o]->params[i];
				if (camera_model_param(m, p->group ? p->group : p->key) ||
				    (p->group && camera_model_param(m, p->key) &&
				     camera_model_param(m, p->key)->group))
					continue;
				bool has_top = false;
				for (int q = 0; q < m->nparams; q++)
					has_top = has_top || !strcmp(m->params[q].group
								     ? m->params[q].group
								     : m->params[q].key,
								     p->group ? p->group : p->key);
				if (has_top)
					continue;
				char opt[64], args[256], want[160];
				option_of(p, opt, sizeof opt);
				snprintf(args, sizeof args,
					 "--camera %s %s 1 --width 8 --height 8 -o /nonexistent/x.png",
					 m->name, opt);
				snprintf(want, sizeof want, "%s: the %s camera takes no %s", opt,
					 m->name, opt);
				int rc = run(args, out, sizeof out);
				tried++;
				if (!CHECK(rc == 2 && strstr(out, want)))
					fprintf(stderr, "    sewerrt %s: exit %d, said: %s", args, rc,
						out);
			}
		}
	}
	fprintf(stderr, "     %d model/option pairs refused\n", tried);
	CHECK(tried > 50);
}

/* Names, aliases and keys are unique; each parameter's storage lies in
 * the description and apart from the model's others; defaults lie in
 * their ranges; every model's defaults make a camera. */
static void registry_tables_are_sound(void)
{
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		const struct camera_model *m = camera_models[k];
		CHECK(m->kind == (enum srt_camera_kind)k);
		CHECK(camera_model_find(m->name) == m);
		for (const char *const *a = m->aliases; a && *a; a++)
			CHECK(camera_model_find(*a) == m);
		CHECK(m->setup && m->export_json && m->title && m->doc);
		CHECK(k == SRT_CAMERA_PLAIN || (m->project && m->unproject));
		for (int i = 0; i < m->nparams; i++) {
			const struct srt_camera_param *p = &m->params[i];
			size_t size = p->type == SRT_PARAM_LIST ? (size_t)(p->max_count + 1) * sizeof(double)
				      : p->type == SRT_PARAM_CHOICE ? sizeof(int) : sizeof(double);
			CHECK(p->offset + size <= sizeof(struct srt_camera_desc));
			CHECK(p->doc && p->doc[0]);
			/* no key of the pose, no option of the program's own */
			static const char *const reserved[] = {
				"type", "position", "look_at", "up", "direction", "camera", "width",
				"height", "output", "mask", "aov", "camera_file", "samples", "filter",
				"seed", "adaptive", "depth", "threads", "min_weight", "accel",
				"no_bounds", "help", "version"};
			for (size_t r = 0; r < sizeof reserved / sizeof reserved[0]; r++)
				if (!CHECK(strcmp(p->group ? p->group : p->key, reserved[r])))
					fprintf(stderr, "    %s.%s takes a reserved name\n", m->name,
						p->key);
			for (int j = 0; j < i; j++) {
				const struct srt_camera_param *q = &m->params[j];
				size_t qsize = q->type == SRT_PARAM_LIST
						       ? (size_t)(q->max_count + 1) * sizeof(double)
					       : q->type == SRT_PARAM_CHOICE ? sizeof(int) : sizeof(double);
				CHECK(strcmp(p->key, q->key) || (p->group && q->group && strcmp(p->group, q->group)));
				/* storage apart: [offset, offset + size) do not overlap */
				if (!CHECK(p->offset + size <= q->offset || q->offset + qsize <= p->offset))
					fprintf(stderr, "    %s: %s and %s share storage\n", m->name,
						p->key, q->key);
			}
			if (p->type == SRT_PARAM_NUMBER) {
				bool in = (p->min_open ? p->def > p->min : p->def >= p->min) &&
					  (p->max_open ? p->def < p->max : p->def <= p->max);
				if (!CHECK(in))
					fprintf(stderr, "    %s.%s: default %g outside its range\n",
						m->name, p->key, p->def);
			}
		}
		struct srt_camera_desc d = {.position = {0, 0, 5}, .up = {0, 1, 0}};
		srt_camera_desc_reset(&d, m->kind);
		struct srt_error err = {.code = SRT_OK};
		struct srt_camera *cam = srt_camera_create(&d, 64, 48, &err);
		if (!CHECK(cam != NULL))
			fprintf(stderr, "    %s's defaults: %s\n", m->name, err.message);
		srt_camera_destroy(cam);
	}
	/* what the scene loader's tables hold */
	int names = 0;
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		names++;
		for (const char *const *a = camera_models[k]->aliases; a && *a; a++)
			names++;
	}
	static struct text keys;
	keys.len = 0;
	keys_table(&keys);
	int rows = 0;
	for (const char *c = keys.buf; *c; c++)
		rows += *c == '\n';
	/* the camera object's placement keys (json_camera.c: type, position,
	 * center, look_at, up, direction, and a rig camera's name, width,
	 * height, pose; "model" answered) beside the models' */
	CHECK(names < CAMERA_MAX_KEYS && rows + 11 <= CAMERA_MAX_KEYS);
	CHECK(camera_model_find("kannala-brandt") == camera_models[SRT_CAMERA_KANNALA_BRANDT]);
	CHECK(camera_model_find("spherical") == NULL);
}

/* Set and read back by key; a key of another model, or a wrong count, is
 * refused naming the key. */
static void desc_set_and_get_by_key(void)
{
	struct srt_camera_desc d = {.position = {0, 0, 5}};
	srt_camera_desc_reset(&d, SRT_CAMERA_KANNALA_BRANDT);
	struct srt_error err = {.code = SRT_OK};
	double v = 0.25, got[4];
	CHECK(srt_camera_desc_set(&d, "k3", &v, 1, &err) && d.k3 == 0.25);
	CHECK(srt_camera_desc_set(&d, "distortion.k4", &v, 1, &err) && d.k4 == 0.25);
	CHECK(srt_camera_desc_get(&d, "k3", got, 4) == 1 && got[0] == 0.25);
	CHECK(!srt_camera_desc_set(&d, "xi", &v, 1, &err));
	CHECK(!strcmp(err.field, "xi") && strstr(err.message, "kannala_brandt"));
	CHECK(srt_camera_desc_get(&d, "xi", got, 4) == -1);
	double two[2] = {1, 2};
	CHECK(!srt_camera_desc_set(&d, "fov", two, 2, &err) && !strcmp(err.field, "fov"));
	srt_camera_desc_reset(&d, SRT_CAMERA_FISHEYE);
	CHECK(srt_camera_desc_set_choice(&d, "law", "equisolid", &err) &&
	      d.law == SRT_FISHEYE_EQUISOLID);
	CHECK(!srt_camera_desc_set_choice(&d, "law", "fish", &err) &&
	      strstr(err.message, "orthographic, equidistant, equisolid, stereographic"));
	/* reset keeps the pose and nothing else */
	d.position = (struct srt_vec3){1, 2, 3};
	d.fx = 99;
	srt_camera_desc_reset(&d, SRT_CAMERA_UCM);
	CHECK(d.position.y == 2 && d.fx == 0 && d.alpha == 0.6 && d.law == 0);
	const char *keys[] = {"fov", "fx"};
	CHECK(!srt_camera_check_given(SRT_CAMERA_PINHOLE, keys, 2, &err) &&
	      !strcmp(err.field, "fx"));
	CHECK(srt_camera_check_given(SRT_CAMERA_FISHEYE, keys, 2, &err));
}

/* Every model in the registry, at its defaults, both ways: a pixel's ray,
 * a point on it projected back, lands on the pixel (1e-6 px); a direction
 * the camera sees, projected and turned back into a ray, is the direction
 * (1e-9 rad). A model added to the list is held to this without a line of
 * its own here. */
static void every_model_at_its_defaults_inverts_itself(void)
{
	struct test_rng rng = {20261215};
	for (int k = 0; k < SRT_CAMERA_KIND_COUNT; k++) {
		struct srt_camera_desc d = {.position = {1, 2, 3}, .look_at = {0, 1, -2},
					    .up = {0, 1, 0}};
		srt_camera_desc_reset(&d, (enum srt_camera_kind)k);
		struct camera cam;
		struct srt_error err = {.code = SRT_OK};
		if (!CHECK(camera_init(&cam, &d, 160, 120, &err))) {
			fprintf(stderr, "    %s: %s\n", camera_models[k]->name, err.message);
			continue;
		}
		int rays = 0, seen = 0, bad_px = 0, bad_dir = 0;
		double worst_px = 0, worst_rad = 0;
		for (int n = 0; n < 2000; n++) {
			double px = test_rand(&rng) * 160, py = test_rand(&rng) * 120;
			struct ray r;
			if (!camera_generate(&cam, px, py, 0.5, 0.5, &r))
				continue;
			rays++;
			double qx = NAN, qy = NAN;
			bool ok = camera_project(&cam, ray_at(&r, 0.5 + 20 * test_rand(&rng)), &qx, &qy);
			double e = ok ? hypot(qx - px, qy - py) : INFINITY;
			worst_px = fmax(worst_px, e);
			bad_px += !(e <= 1e-6);
		}
		for (int n = 0; n < 2000 && k != SRT_CAMERA_PLAIN; n++) {
			/* a uniform direction on the sphere, seen from the centre */
			double z = 2 * test_rand(&rng) - 1, phi = 2 * PI * test_rand(&rng);
			double s = sqrt(fmax(0.0, 1 - z * z));
			struct vec3 dir = v3(s * cos(phi), s * sin(phi), z);
			double px, py;
			if (!camera_project(&cam, v3_add(cam.center, v3_scale(dir, 7)), &px, &py) ||
			    px <= 0 || py <= 0 || px >= 160 || py >= 120)
				continue;
			struct ray r;
			if (!camera_generate(&cam, px, py, 0.5, 0.5, &r)) {
				bad_dir++;
				continue;
			}
			seen++;
			double e = v3_angle(r.dir, dir);
			worst_rad = fmax(worst_rad, e);
			bad_dir += !(e <= 1e-9);
		}
		if (!CHECK(rays > 200 && bad_px == 0) ||
		    !CHECK(k == SRT_CAMERA_PLAIN || (seen > 100 && bad_dir == 0)))
			fprintf(stderr, "    %s: %d rays (%d off, worst %.3g px), %d directions seen "
					"(%d off, worst %.3g rad)\n", camera_models[k]->name, rays, bad_px,
				worst_px, seen, bad_dir, worst_rad);
	}
}

const struct test_case tests_registry[] = {
	{"every_model_at_its_defaults_inverts_itself", every_model_at_its_defaults_inverts_itself},
	{"registry_tables_are_sound", registry_tables_are_sound},
	{"desc_set_and_get_by_key", desc_set_and_get_by_key},
	{"every_model_has_its_table_in_cameras_md", every_model_has_its_table_in_cameras_md},
	{"scene_format_lists_every_model_and_key", scene_format_lists_every_model_and_key},
	{"help_lists_every_model_and_option", help_lists_every_model_and_option},
	{"every_option_is_refused_for_a_model_that_does_not_take_it",
	 every_option_is_refused_for_a_model_that_does_not_take_it},
	{NULL, NULL},
};
