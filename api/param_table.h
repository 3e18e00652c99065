/*
 * param_table.h -- THE table of request parameters: one API_PARAM row each,
 * included by api/params.h (the ids) and api/params.c (the rows). No include
 * guard: it is read once per expansion of API_PARAM.
 *
 * Bounds of engine options come from core/ap.h (AP_*), which
 * ap_options_check() uses too. [G] = Guskov's paper, [N] = docs/conventions.md.
 */
API_PARAM(SCHEME, .name = "scheme", .type = API_T_ENUM, .where = API_IN_ALL,
          .choices = ap_scheme_names, .def = "clamped", .metavar = "NAME",
          .help = "clamped: [G 3.2], beta clamped per vertex, bijective; anisotropic: [G 3.1] "
                  "unclamped, may flip; conservative: split corners only; floater: [G eq. 3]; "
                  "floater1997: Floater's average; uniform: the umbrella")
API_PARAM(BETA, .name = "beta", .type = API_T_BETA, .where = API_IN_ALL, .lo = AP_BETA_MIN,
          .hi = INFINITY, .def = "0", .metavar = "B",
          .help = "weight of the stretch term [G 3.1]; 0 gives floater. A list solves each "
                  "(a sweep) and answers the best grid; auto searches beta (and the field) for "
                  "the best grid")
API_PARAM(CLAMP_FACTOR, .name = "clamp_factor", .type = API_T_NUMBER, .where = API_IN_ALL,
          .lo = AP_CLAMP_FACTOR_MIN, .lo_open = true, .hi = AP_CLAMP_FACTOR_MAX, .def = "0.9",
          .metavar = "K", .help = "kappa: clamped uses beta_eff = min(beta, kappa beta_max) [N]")
API_PARAM(DIRECTIONS, .name = "directions", .type = API_T_VECTORS, .where = API_IN_ALL,
          .metavar = "FILE",
          .help = "one x y z vector per face, in face order (its length matters, its sign "
                  "not); with smooth, '-' (or null) for a face with none")
API_PARAM(FIELD, .name = "field", .type = API_T_FIELD, .where = API_IN_ALL, .metavar = "GEN",
          .help = "a direction field made from the surface, instead of directions: "
                  "constant:X,Y,Z, radial:X,Y,Z, radial-vertex:ID, curvature-min, curvature-max, "
                  "feature[:Q] (docs/fields.md)")
API_PARAM(SMOOTH, .name = "smooth", .type = API_T_SMOOTH, .where = API_IN_ALL, .def = "false",
          .help = "smooth the field as a line field (Knoppel et al. 2013); given faces are hard "
                  "constraints, directions may be sparse ('-' lines, null entries)")
API_PARAM(SMOOTH_WEIGHT, .name = "smooth_weight", .type = API_T_NUMBER, .where = API_IN_ALL,
          .lo = 0, .lo_open = true, .hi = INFINITY, .metavar = "W",
          .help = "smooth with soft constraints: the given faces' weight against smoothness (1 "
                  "counts like one neighbour, 0.01 smooths over about 10 faces)")
API_PARAM(FIELD_SCALE, .name = "field_scale", .type = API_T_NUMBER, .where = API_IN_ALL, .lo = 0,
          .lo_open = true, .hi = INFINITY, .def = "1", .metavar = "S",
          .help = "multiply the field's length by S (beta_max scales as 1/S^2)")
API_PARAM(OUTPUT_FIELD, .name = "output_field", .type = API_T_BOOL, .where = API_IN_ALL,
          .def = "false", .help = "add the per-face field used to the document (field.vectors)")
API_PARAM(CORNERS, .name = "corners", .type = API_T_IDS4, .where = API_IN_ALL, .metavar = "a,b,c,d",
          .help = "0-based boundary vertex ids, in boundary order, for the corners (0,0), (1,0), "
                  "(1,1), (0,1)")
API_PARAM(GRID, .name = "grid", .type = API_T_GRID, .where = API_IN_ALL, .lo = AP_GRID_MIN,
          .hi = INT_MAX, .metavar = "RxC", .help = "remeshed grid of R rows and C columns")
API_PARAM(APPROXIMATION, .name = "approximation", .type = API_T_BOOL, .where = API_IN_ALL,
          .def = "true",
          .help = "measure how well the grid approximates the surface (the approximation "
                  "section; about 10^4 exact distance queries)")
API_PARAM(PER_VERTEX, .name = "per_vertex", .type = API_T_BOOL, .where = API_IN_ALL, .def = "false",
          .help = "add per-vertex beta_max and beta_eff arrays to the document")
API_PARAM(MESH, .name = "mesh", .type = API_T_MESH, .where = API_IN_FORM | API_IN_JSON,
          .help = "the mesh: OBJ, OFF or JSON, recognised by content")
API_PARAM(OBJ, .name = "obj", .type = API_T_OBJ, .where = API_IN_JSON,
          .help = "the mesh as OBJ text (instead of mesh)")
API_PARAM(PARAMS, .name = "params", .type = API_T_TEXT, .where = API_IN_FORM,
          .help = "a JSON document of parameters, as the JSON body takes them")
API_PARAM(OUTPUT, .name = "output", .type = API_T_ENUM, .where = API_IN_QUERY,
          .choices = api_output_names, .def = "json",
          .help = "what to answer: json (the document), obj or mesh (the input mesh with its "
                  "UVs), grid (the remeshed grid as a quad mesh), picture (with Accept: "
                  "image/svg+xml or image/png)")
API_PARAM(PICTURE, .name = "picture", .type = API_T_ENUM, .where = API_IN_ALL,
          .choices = api_picture_kind_names, .def = "uv", .metavar = "NAME",
          .help = "the picture the svg and png answers show: uv (the UV layout, coloured), grid "
                  "(the remeshed grid over it), texture (a checkerboard through the map), field "
                  "(the direction field on the surface)")
API_PARAM(PICTURE_SIZE, .name = "picture_size", .alias = "size", .type = API_T_INT,
          .where = API_IN_ALL, .lo = API_PICTURE_SIZE_MIN, .hi = API_PICTURE_SIZE_MAX, .def = "512",
          .metavar = "N", .help = "pixels of the picture's longer side")
API_PARAM(PICTURE_COLOR, .name = "picture_color", .alias = "color", .type = API_T_ENUM,
          .where = API_IN_ALL, .choices = api_picture_color_names, .def = "auto", .metavar = "Q",
          .help = "what colours the uv and grid pictures: beta (beta_eff / beta), stretch, area "
                  "(area ratio), none; auto: beta for clamped with beta > 0, else stretch")
API_PARAM(PICTURE_VIEW, .name = "picture_view", .alias = "view", .type = API_T_VEC3,
          .where = API_IN_ALL, .metavar = "x,y,z",
          .help = "texture and field pictures: the direction towards the eye (default: the one of "
                  "least area foreshortening)")
API_PARAM(FORMAT, .name = "format", .type = API_T_ENUM, .where = API_IN_QUERY,
          .choices = api_format_names, .metavar = "NAME",
          .help = "the media type to answer in, instead of the Accept header: json, obj, ply "
                  "(model/x-ply), svg, png, text")
API_PARAM(OUT_JSON, .name = "out_json", .type = API_T_TEXT, .where = API_IN_CLI, .metavar = "FILE",
          .help = "write the JSON document here (default: standard output)")
API_PARAM(OUT_OBJ, .name = "out_obj", .type = API_T_TEXT, .where = API_IN_CLI, .metavar = "FILE",
          .help = "write the input mesh with its UVs (vt lines, f v/vt)")
API_PARAM(OUT_PLY, .name = "out_ply", .type = API_T_TEXT, .where = API_IN_CLI, .metavar = "FILE",
          .help = "write the input mesh with its UVs as binary PLY (u, v vertex properties)")
API_PARAM(OUT_GRID_OBJ, .name = "out_grid_obj", .type = API_T_TEXT, .where = API_IN_CLI,
          .metavar = "FILE", .help = "write the remeshed grid as an OBJ quad mesh (needs --grid)")
API_PARAM(OUT_FIELD, .name = "out_field", .type = API_T_TEXT, .where = API_IN_CLI,
          .metavar = "FILE", .help = "write the per-face field used, one x y z line per face")
API_PARAM(OUT_SVG, .name = "out_svg", .type = API_T_TEXT, .where = API_IN_CLI, .metavar = "FILE",
          .help = "write the picture (--picture) as SVG")
API_PARAM(OUT_PNG, .name = "out_png", .type = API_T_TEXT, .where = API_IN_CLI, .metavar = "FILE",
          .help = "write the picture (--picture) as PNG")
