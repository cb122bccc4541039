openapi: 3.1.0
info:
  title: gaitdecomp
  version: 0.1.0
  summary: Induced position and induced acceleration analysis of human gait (Anderson et al. 2004) on OpenSim models.
  description: |
    A stateless HTTP service over the gaitdecomp library. SI units everywhere (s, rad, m, kg, N, N·m)
    unless a field name or description says otherwise; rotational kinematics are in the unit declared
    by `angle_unit` and are checked against the data (degrees sent as radians, or the reverse, are
    refused, not guessed). Results have the layout of the CLI's `analyze` / `iaa` output, plus
    `computed_by` (software version and model). Kinematics with coordinates only (inverse-kinematics
    output) are accepted: their speeds and accelerations are derived as the CLI derives them, after the
    low-pass filter of the request's `filter`. Every error is an RFC 9457 `application/problem+json`
    document whose `type` is `urn:gaitdecomp:problem:<kind>` (kinds listed under `Problem`).
    When the service is started with `--api-keys-file`, the `/v1` routes need `Authorization: Bearer <key>`
    (RFC 6750): without it, 401 `unauthorized` with `WWW-Authenticate: Bearer realm="gaitdecomp"`; with a
    key that is not one of the file's, 401 `invalid-token` with `WWW-Authenticate: Bearer
    realm="gaitdecomp", error="invalid_token"`. JSON bodies (and the multipart `options` part) are
    I-JSON (RFC 7493): an object with a key twice is refused (422 `duplicate-key`, the object's pointer
    and the key named), not read as its last value. A request with Content-Type, Content-Length,
    Authorization or X-Request-Id twice is refused (400 `invalid-header`), as is any query string (400
    `invalid-query`: no route reads query parameters, options go in the body). Bodies are read as they
    are, in UTF-8: a Content-Encoding other than identity, or a charset other than utf-8 or us-ascii, is
    415 `unsupported-media-type` (and so is a part's Content-Transfer-Encoding other than 7bit, 8bit or
    binary). Answers are gzip-compressed (`Content-Encoding: gzip`, `Vary: accept-encoding`) when the
    request's `Accept-Encoding` accepts gzip, and sent as they are otherwise. Every answer carries
    `x-request-id`: the request's own when it is 1-128 characters of `A-Za-z0-9-_.:`, else one of ours. Input echoed in a problem (an
    id, a name, a key) is cut to its first 200 characters, "…" and its length.
servers:
  - url: http://127.0.0.1:8080
security:
  - {}
  - bearer: []
paths:
  /v1/induced-positions:
    post:
      operationId: inducedPositions
      summary: Induced positions over an interval (the 2004 paper's analysis)
      description: |
        Per-muscle, per-group, per-joint-moment, gravity, velocity and initial-velocity contributions to
        the change of every coordinate over the interval, induced velocities if asked, the
        reconstruction check, the events and processing used, and the model and version that
        computed it. The same analysis as the CLI `gaitdecomp analyze` (bit for bit).

        The answer's media type follows `Accept` (RFC 9110 §12.5.1, q-values honoured; the most
        specific range decides; equal qualities go to JSON): `application/json` (also for `*/*`,
        `application/*` or no Accept) is the result document; `text/html` (or `text/*`, or a
        browser's Accept) is the HTML gait report, one self-contained file (inline SVG and CSS,
        no script needed to see it, A4 print): the reconstruction check in words first, the
        header (model, trial, interval and how it was found, contact model, integration rule,
        whether the forces were estimated), the warnings, and the paper's Figs. 1–5 for the swing
        knee, with the result document embedded as `<script type="application/json"
        id="gaitdecomp-result">` and every printed number tracing to it (`data-value`,
        `data-source` JSON pointers, `data-scale`, `data-precision`). The report always has the
        time series Fig. 1 draws (whatever `time_series` asks); the embedded document leaves out
        only the per-contributor series. For the same files it is the file the CLI's `analyze
        --report` writes (multipart: the parts' file names name the model and the trial, as the
        CLI's file names do). Neither acceptable: 406 `not-acceptable`. Answers carry `Vary:
        accept`.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/InducedPositionsRequest'}
            examples:
              standing: {$ref: '#/components/examples/standing_positions'}
              standing_from_coordinates: {$ref: '#/components/examples/standing_positions_from_q'}
          multipart/form-data:
            schema: {$ref: '#/components/schemas/InducedPositionsMultipart'}
            encoding:
              options: {contentType: 'application/json, text/plain'}
              model: {contentType: 'text/*, application/xml, application/octet-stream'}
              actuators: {contentType: 'text/*, application/xml, application/octet-stream'}
              kinematics: {contentType: 'text/*, application/xml, application/octet-stream'}
              speeds: {contentType: 'text/*, application/xml, application/octet-stream'}
              accelerations: {contentType: 'text/*, application/xml, application/octet-stream'}
              forces: {contentType: 'text/*, application/xml, application/octet-stream'}
              external_loads: {contentType: 'text/*, application/xml, application/octet-stream'}
              grf: {contentType: 'text/*, application/xml, application/octet-stream'}
      responses:
        '200':
          description: The induced positions (JSON), or the HTML gait report when Accept prefers text/html.
          headers:
            Vary: {schema: {type: string, const: accept}, description: The answer depends on Accept.}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/InducedPositionsResult'}
            text/html:
              schema: {type: string, description: 'The HTML gait report (charset utf-8): one self-contained file with the five figures as inline SVG and the result document embedded.'}
        '400': {$ref: '#/components/responses/Problem'}
        '401': {$ref: '#/components/responses/Problem'}
        '404': {$ref: '#/components/responses/Problem'}
        '406': {$ref: '#/components/responses/NotAcceptable'}
        '413': {$ref: '#/components/responses/Problem'}
        '415': {$ref: '#/components/responses/Problem'}
        '422': {$ref: '#/components/responses/Problem'}
        '500': {$ref: '#/components/responses/Problem'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Problem'}
  /v1/induced-accelerations:
    post:
      operationId: inducedAccelerations
      summary: Induced accelerations per frame and contributor (the CLI's `iaa` output)
      description: |
        The same analysis as the CLI `gaitdecomp iaa` (bit for bit), from a JSON body or from the lab's
        files as `multipart/form-data` (the parts of the induced-positions multipart, with the options
        of this route in the `options` part); both give the same document.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/InducedAccelerationsRequest'}
            examples:
              standing: {$ref: '#/components/examples/standing_accelerations'}
          multipart/form-data:
            schema: {$ref: '#/components/schemas/InducedAccelerationsMultipart'}
            encoding:
              options: {contentType: 'application/json, text/plain'}
              model: {contentType: 'text/*, application/xml, application/octet-stream'}
              actuators: {contentType: 'text/*, application/xml, application/octet-stream'}
              kinematics: {contentType: 'text/*, application/xml, application/octet-stream'}
              speeds: {contentType: 'text/*, application/xml, application/octet-stream'}
              accelerations: {contentType: 'text/*, application/xml, application/octet-stream'}
              forces: {contentType: 'text/*, application/xml, application/octet-stream'}
              external_loads: {contentType: 'text/*, application/xml, application/octet-stream'}
              grf: {contentType: 'text/*, application/xml, application/octet-stream'}
      responses:
        '200':
          description: Per-frame induced accelerations and checks.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/InducedAccelerationsResult'}
        '400': {$ref: '#/components/responses/Problem'}
        '401': {$ref: '#/components/responses/Problem'}
        '404': {$ref: '#/components/responses/Problem'}
        '406': {$ref: '#/components/responses/NotAcceptable'}
        '413': {$ref: '#/components/responses/Problem'}
        '415': {$ref: '#/components/responses/Problem'}
        '422': {$ref: '#/components/responses/Problem'}
        '500': {$ref: '#/components/responses/Problem'}
        '503': {$ref: '#/components/responses/Overloaded'}
        '504': {$ref: '#/components/responses/Problem'}
  /v1/models/inspect:
    post:
      operationId: inspectModel
      summary: What the service understands of an uploaded model, before a lab commits to it
      description: An unsupported element is a 422 problem naming the element, its name and line; ignored parts (markers, geometry, ...) are listed in `ignored`.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: '#/components/schemas/InspectRequest'}
            examples:
              pendulum: {$ref: '#/components/examples/inspect_pendulum'}
          application/xml:
            schema: {type: string, description: The .osim text itself.}
      responses:
        '200':
          description: The model as the service reads it.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ModelDescription'}
        '400': {$ref: '#/components/responses/Problem'}
        '401': {$ref: '#/components/responses/Problem'}
        '406': {$ref: '#/components/responses/NotAcceptable'}
        '413': {$ref: '#/components/responses/Problem'}
        '415': {$ref: '#/components/responses/Problem'}
        '422': {$ref: '#/components/responses/Problem'}
        '503': {$ref: '#/components/responses/Overloaded'}
  /v1/models:
    get:
      operationId: listModels
      summary: The models available (built-in and those loaded from --models-dir at start)
      responses:
        '200':
          description: Model summaries.
          content:
            application/json:
              schema:
                type: object
                required: [models]
                properties:
                  models: {type: array, items: {$ref: '#/components/schemas/ModelSummary'}}
        '401': {$ref: '#/components/responses/Problem'}
  /v1/models/{id}:
    get:
      operationId: getModel
      summary: One available model, described
      parameters:
        - name: id
          in: path
          required: true
          schema: {type: string, examples: [gaitdecomp-default-23dof]}
      responses:
        '200':
          description: The model.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/ModelDescription'}
        '401': {$ref: '#/components/responses/Problem'}
        '404': {$ref: '#/components/responses/Problem'}
  /healthz:
    get:
      operationId: healthz
      summary: Liveness (the process answers)
      security: [{}]
      responses:
        '200':
          description: Alive.
          content:
            application/json:
              schema: {type: object, required: [status], properties: {status: {const: ok}}}
  /readyz:
    get:
      operationId: readyz
      summary: Readiness (503 while shutting down)
      security: [{}]
      responses:
        '200':
          description: Ready.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Ready'}
        '503':
          description: Draining.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Ready'}
  /metrics:
    get:
      operationId: metrics
      summary: Prometheus text metrics
      description: gaitdecomp_requests_total{route,method,status}, gaitdecomp_request_duration_seconds (histogram by route), gaitdecomp_queue_depth, gaitdecomp_workers_busy, gaitdecomp_workers, gaitdecomp_queue_capacity, gaitdecomp_rejected_total, gaitdecomp_deadline_exceeded_total, gaitdecomp_panics_total (written by prometheus-client; the series of a metric in no fixed order).
      security: [{}]
      responses:
        '200':
          description: Exposition format 0.0.4.
          content:
            text/plain: {schema: {type: string}}
  /openapi.json:
    get:
      operationId: openapi
      summary: This document, as JSON
      security: [{}]
      responses:
        '200':
          description: The OpenAPI 3.1 document.
          content:
            application/json: {schema: {type: object}}
components:
  securitySchemes:
    bearer: {type: http, scheme: bearer, description: "An API key of the service's --api-keys-file."}
  responses:
    Problem:
      description: An RFC 9457 problem.
      headers:
        x-request-id: {schema: {type: string}, description: The request id (also in every log line).}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    NotAcceptable:
      description: Accept matches none of the media types the route answers (induced-positions application/json and text/html; the other POST routes application/json); the detail names them. The GET routes answer their one media type whatever Accept says.
      headers:
        x-request-id: {schema: {type: string}, description: The request id (also in every log line).}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
    Overloaded:
      description: Every worker is busy and the queue is full (or the service is shutting down).
      headers:
        Retry-After: {schema: {type: integer}, description: Seconds to wait before retrying.}
      content:
        application/problem+json:
          schema: {$ref: '#/components/schemas/Problem'}
  schemas:
    SeriesMap:
      type: object
      description: One series per name; every series as long as its table's `time_s`.
      additionalProperties: {type: array, items: {type: number}}
    Xyz:
      type: object
      additionalProperties: false
      required: [x, y, z]
      description: Ground-frame (or the stated frame's) x, y, z components, each a series on the loads' time_s.
      properties:
        x: {type: array, items: {type: number}, description: x component (unit of the parent field).}
        y: {type: array, items: {type: number}, description: y component (vertical in OpenSim's ground).}
        z: {type: array, items: {type: number}, description: z component.}
    ModelRef:
      type: object
      additionalProperties: false
      description: 'A registered model by `id`, or the .osim text inline as `osim`: exactly one of the two (neither, or both: 422 invalid-model-reference at /model); `actuators_xml` adds a CMC/RRA actuator file (reserves, residuals) to either.'
      oneOf:
        - {required: [id], not: {required: [osim]}}
        - {required: [osim], not: {required: [id]}}
      properties:
        id: {type: string, description: 'A model id of GET /v1/models (e.g. gaitdecomp-default-23dof).'}
        osim: {type: string, description: The .osim document (OpenSim 4.x), at most --max-model-bytes.}
        actuators_xml: {type: string, description: A CMC/RRA actuator ForceSet .xml added to the model.}
    Kinematics:
      type: object
      additionalProperties: false
      required: [time_s, angle_unit, coordinates]
      description: 'Generalized coordinates, speeds and accelerations on one time grid, by the model''s coordinate names (every unlocked coordinate; a CoordinateCouplerConstraint''s dependent coordinate, e.g. the Rajagopal patella''s knee_angle_r_beta, may be left out: it is computed from its coupler). Speeds and accelerations both, or neither: then (inverse-kinematics output) q is low-pass filtered as `filter` says (default: zero-lag Butterworth at 6 Hz) and u, u̇ are the exact derivatives of a quintic spline through it, as the CLI does without --speeds/--accelerations; this needs at least 6 uniformly sampled frames.'
      properties:
        time_s: {type: array, items: {type: number}, description: 'Frame times (s), strictly increasing; at most --max-frames.'}
        angle_unit:
          type: string
          enum: [deg, rad]
          description: 'Unit of rotational coordinates (MotionType Rotational: deg or rad), their speeds (deg/s, rad/s) and accelerations (deg/s², rad/s²). Checked against the data; translational coordinates are always m, m/s, m/s², and coordinates of MotionType Coupled (e.g. knee_angle_r_beta) always rad, rad/s, rad/s², as OpenSim writes them.'
        coordinates: {$ref: '#/components/schemas/SeriesMap', description: 'q per coordinate: angle_unit (rotational) or m (translational).'}
        speeds: {$ref: '#/components/schemas/SeriesMap', description: 'u = dq/dt per coordinate: angle_unit/s or m/s (with accelerations, or neither).'}
        accelerations: {$ref: '#/components/schemas/SeriesMap', description: 'du/dt per coordinate: angle_unit/s² or m/s² (with speeds, or neither).'}
    Filter:
      type: object
      additionalProperties: false
      description: 'The low-pass filter on q when speeds and accelerations are derived from it (kinematics with coordinates only; refused, 422 bad-option, when they are given): a zero-lag Butterworth (2nd order run forward and backward, 4th order, −3 dB at the cutoff), the CLI''s --filter-hz / --no-filter. Absent: 6 Hz. What was done is said in the induced positions'' processing.kinematics.'
      properties:
        enabled: {type: boolean, description: 'false: q is not filtered (the CLI''s --no-filter; then give no cutoff_Hz); default true.'}
        cutoff_Hz: {type: number, exclusiveMinimum: 0, description: 'Cutoff frequency (Hz), default 6 (the CLI''s --filter-hz). Positive and below 0.802 × the Nyquist frequency of the kinematics (0.401 × their sampling rate, e.g. 24.06 Hz at 60 Hz): each pass filters at cutoff / 0.802, which must stay below Nyquist; otherwise 422 bad-filter at /filter/cutoff_Hz.'}
    ActuatorForces:
      description: 'The actuator forces: given as series, or computed by static optimization.'
      oneOf:
        - $ref: '#/components/schemas/ActuatorForceSeries'
        - $ref: '#/components/schemas/ForcesFrom'
    ActuatorForceSeries:
      type: object
      additionalProperties: false
      required: [time_s, forces_N]
      description: Actuator forces by actuator name (e.g. CMC Actuation_force); every actuator of the model (and actuator file) and no other name. Interpolated linearly onto the kinematics frames.
      properties:
        time_s: {type: array, items: {type: number}, description: Times (s), strictly increasing, covering the analysed frames.}
        forces_N: {$ref: '#/components/schemas/SeriesMap', description: 'Force per actuator: N for muscles and path/point actuators, N·m for torque and coordinate actuators.'}
    ForcesFrom:
      type: object
      additionalProperties: false
      required: [from]
      description: 'Compute the actuator forces instead of sending them: static_optimization = OpenSim 4.6''s Static Optimization at the analysed frames (sum of squared activations and controls over every actuator, subject to the equations of motion at the request''s q, u, u̇; the muscles'' force capacity with a rigid tendon as OpenSim computes it for Thelen2003Muscle, Millard2012EquilibriumMuscle and DeGrooteFregly2016Muscle, muscle activations from their min_control (0.01 for Thelen and Millard muscles) to 1). The answer then has a "forces" block (estimated: true, the method, per-frame convergence, the reserves'' share, activations and forces, and limits: actuators at a bound of their control range, muscles at full activation, muscles with no force capacity at some frames) and says so in its warnings where the reserves carry more than 10 % of the joint moments, where an actuator other than a muscle ends at a bound of its control range, and where a muscle can produce no force; frames where the equations of motion cannot be met are refused (422 static-optimization-infeasible). Locked coordinates and coordinate couplers are handled as OpenSim does (the unconstrained coordinates'' accelerations are the equations); models with other muscle classes or prescribed coordinates are refused (422).'
      properties:
        from: {type: string, enum: [static_optimization]}
    ExternalForce:
      type: object
      additionalProperties: false
      required: [applied_to_body]
      description: One measured external load (OpenSim ExternalForce), e.g. one foot's ground reaction.
      properties:
        name: {type: string, minLength: 1, description: 'Name (default load<i>), each load''s its own (a blank name or one of an earlier load: 422 external-loads-data at its name).'}
        applied_to_body: {type: string, description: Body the load acts on (e.g. calcn_r).}
        force_expressed_in_body: {type: string, description: 'Frame of force_N and torque_Nm (default ground).'}
        point_expressed_in_body: {type: string, description: 'Frame of point_m (default ground).'}
        force_N: {$ref: '#/components/schemas/Xyz', description: Force (N).}
        point_m: {$ref: '#/components/schemas/Xyz', description: 'Point of application, centre of pressure (m); absent: the body origin.'}
        torque_Nm: {$ref: '#/components/schemas/Xyz', description: Free torque (N·m).}
    ExternalLoads:
      type: object
      additionalProperties: false
      required: [time_s, forces]
      description: The measured loads on their own time grid (evaluated at the frame times as OpenSim does, by an interpolating GCVSpline of degree 3 per component, fitted on the analysed span; within rounding, 1e-13 relative, of OpenSim's whole-file fit).
      properties:
        time_s: {type: array, items: {type: number}, description: 'Sample times (s), strictly increasing, covering the frames.'}
        forces: {type: array, items: {$ref: '#/components/schemas/ExternalForce'}, description: The loads.}
    Contact:
      type: object
      additionalProperties: false
      description: The contact model that replaces the measured ground reaction.
      properties:
        model: {type: string, enum: [rolling, weld, point, none], description: 'rolling (OpenSim RollingOnSurfaceConstraint, default), weld, point, or none (measured loads applied as a contributor; then bodies, force_threshold_N and switching_rule are refused: 422 bad-option at /contact).'}
        bodies: {type: array, uniqueItems: true, items: {type: string}, description: 'Bodies that can contact the ground (default: the bodies the loads act on); each once (422 bad-option at the repeated one).'}
        force_threshold_N: {type: number, description: 'A foot is constrained while its measured force exceeds this (N, default 10).'}
        switching_rule: {type: string, enum: [norm, vertical], description: 'norm: |F| (OpenSim, default); vertical: F_y.'}
    PositionsInterval:
      type: object
      additionalProperties: false
      description: 'The interval: from_s/to_s (default: the whole kinematics), or times_s (the frame grid itself), or start_event + end_event (found from the swing side''s vertical ground reaction).'
      properties:
        from_s: {type: number, description: First time (s).}
        to_s: {type: number, description: Last time (s).}
        times_s: {type: array, minItems: 1, uniqueItems: true, items: {type: number}, description: 'Times (s): the nearest kinematics frames; at least one, each once (422 bad-interval).'}
        start_event: {type: string, enum: [toe-off], description: Start at toe-off of the swing side (needs side).}
        end_event: {type: string, enum: [peak-knee-flexion, heel-strike], description: End at peak knee flexion or the last frame before heel strike.}
    IaaInterval:
      type: object
      additionalProperties: false
      description: 'The frames: from_s/to_s (default: every frame) or times_s.'
      properties:
        from_s: {type: number, description: First time (s).}
        to_s: {type: number, description: Last time (s).}
        times_s: {type: array, minItems: 1, uniqueItems: true, items: {type: number}, description: 'Times (s): the nearest kinematics frames; at least one, each once (422 bad-interval).'}
    Groups:
      type: object
      additionalProperties: false
      description: Group overrides.
      properties:
        anatomical: {type: object, propertyNames: {minLength: 1}, additionalProperties: {type: array, uniqueItems: true, items: {type: string}}, description: 'Anatomical group -> base muscle names (replaces the paper''s members); each member once, each group named (422 invalid-groups).'}
        custom: {type: object, propertyNames: {minLength: 1}, additionalProperties: {type: array, uniqueItems: true, items: {type: string}}, description: 'Extra group -> contributor names; each member once, each group named (422 invalid-groups).'}
    Events:
      type: object
      additionalProperties: false
      description: Gait event detection from the vertical ground reaction.
      properties:
        threshold_N: {type: number, description: 'Vertical force threshold (N, default 10).'}
        hysteresis_N: {type: number, description: 'Heel strike needs threshold + hysteresis (N, default 0).'}
    InducedPositionsRequest:
      type: object
      additionalProperties: false
      required: [model, kinematics, external_loads]
      properties:
        model: {$ref: '#/components/schemas/ModelRef'}
        kinematics: {$ref: '#/components/schemas/Kinematics'}
        actuator_forces: {$ref: '#/components/schemas/ActuatorForces', description: 'Absent: only the net-joint-moment decomposition.'}
        external_loads: {$ref: '#/components/schemas/ExternalLoads'}
        contact: {$ref: '#/components/schemas/Contact'}
        interval: {$ref: '#/components/schemas/PositionsInterval'}
        side: {type: string, enum: [r, l], description: 'Swing side (groups, events); inferred when exactly one foot is unloaded at t0.'}
        stride: {type: integer, minimum: 1, description: 'Use every N-th frame of the interval (the last always), default 1.'}
        integration: {type: string, enum: [trapezoid, cubic], description: 'Double integration: cumulative trapezoid (default, as the OpenSim-based references) or natural cubic spline.'}
        groups: {$ref: '#/components/schemas/Groups'}
        events: {$ref: '#/components/schemas/Events'}
        induced_velocities: {type: boolean, description: 'Also report induced velocities (deg/s, m/s); default false.'}
        time_series: {type: boolean, description: 'Also report every quantity per frame ([frame][coordinate], deg or m; deg/s or m/s for induced velocities), in `time_series` and `joint_moment_decomposition.time_series`; default false: the values at t1 only. The series are nearly all of an answer''s size (about 3.5 MB for 100 frames of the built-in model against about 0.1 MB without).'}
        residual_threshold_deg: {type: number, description: 'Reconstruction residual at t1 above which a coordinate is flagged (deg; translations: this /100 in m); default 1.'}
        filter: {$ref: '#/components/schemas/Filter'}
    InducedAccelerationsRequest:
      type: object
      additionalProperties: false
      required: [model, kinematics, external_loads]
      properties:
        model: {$ref: '#/components/schemas/ModelRef'}
        kinematics: {$ref: '#/components/schemas/Kinematics'}
        actuator_forces: {$ref: '#/components/schemas/ActuatorForces', description: 'Required unless joint_moments (send the series, or {"from": "static_optimization"} to compute them).'}
        external_loads: {$ref: '#/components/schemas/ExternalLoads'}
        contact: {$ref: '#/components/schemas/Contact'}
        interval: {$ref: '#/components/schemas/IaaInterval'}
        joint_moments: {type: boolean, description: 'Decompose by net joint moment (inverse dynamics with the measured loads) instead of by actuator; default false.'}
        filter: {$ref: '#/components/schemas/Filter'}
    MultipartOptions:
      type: object
      additionalProperties: false
      description: The `options` part (JSON) of a multipart induced position analysis; the same fields as the JSON request, plus model_id and angle_unit.
      properties:
        model_id: {type: string, description: A registered model id (instead of the model part).}
        actuator_forces: {$ref: '#/components/schemas/ForcesFrom', description: 'Compute the actuator forces (then send no forces part).'}
        angle_unit: {type: string, enum: [deg, rad], description: 'Unit of the files'' rotational columns (MotionType Rotational; Coupled columns are always rad), overriding their inDegrees header (checked against the data).'}
        contact: {$ref: '#/components/schemas/Contact'}
        filter: {$ref: '#/components/schemas/Filter'}
        interval: {$ref: '#/components/schemas/PositionsInterval'}
        side: {type: string, enum: [r, l], description: Swing side.}
        stride: {type: integer, minimum: 1, description: Frame stride.}
        integration: {type: string, enum: [trapezoid, cubic], description: Double-integration rule.}
        groups: {$ref: '#/components/schemas/Groups'}
        events: {$ref: '#/components/schemas/Events'}
        induced_velocities: {type: boolean, description: Also report induced velocities.}
        time_series: {type: boolean, description: 'Also report the per-frame series (default false; see the JSON request).'}
        residual_threshold_deg: {type: number, description: Reconstruction threshold (deg).}
    InducedAccelerationsMultipartOptions:
      type: object
      additionalProperties: false
      description: The `options` part (JSON) of a multipart induced acceleration analysis; the same fields as the JSON request, plus model_id and angle_unit.
      properties:
        model_id: {type: string, description: A registered model id (instead of the model part).}
        actuator_forces: {$ref: '#/components/schemas/ForcesFrom', description: 'Compute the actuator forces (then send no forces part).'}
        angle_unit: {type: string, enum: [deg, rad], description: 'Unit of the files'' rotational columns (MotionType Rotational; Coupled columns are always rad), overriding their inDegrees header (checked against the data).'}
        contact: {$ref: '#/components/schemas/Contact'}
        filter: {$ref: '#/components/schemas/Filter'}
        interval: {$ref: '#/components/schemas/IaaInterval'}
        joint_moments: {type: boolean, description: 'Decompose by net joint moment instead of by actuator (then the forces part is not needed); default false.'}
    InducedPositionsMultipart:
      type: object
      additionalProperties: false
      required: [kinematics, external_loads, grf]
      description: 'The files a lab has, each part at most once (a missing, repeated or unknown part: 400 invalid-multipart naming the part). The options part is JSON: Content-Type application/json, text/plain or none. The files are UTF-8 text: Content-Type text/* (e.g. text/plain), application/xml, application/octet-stream or none, with no charset but utf-8 or us-ascii; any other Content-Type is 415 unsupported-media-type naming the part, and a part that is not UTF-8 400 invalid-multipart naming it.'
      properties:
        options: {$ref: '#/components/schemas/MultipartOptions'}
        model: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. The .osim (or options.model_id).'}
        actuators: {type: string, contentMediaType: text/plain, description: UTF-8 text. CMC/RRA actuator .xml.}
        kinematics: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. q .sto/.mot (e.g. CMC Kinematics_q.sto, or the IK .mot alone: then u and u̇ are derived from it, see options.filter).'}
        speeds: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. u .sto on the same grid (with accelerations, or neither).'}
        accelerations: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. du/dt .sto on the same grid (with speeds, or neither).'}
        forces: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. Actuator forces .sto (N, N·m), e.g. Actuation_force.sto.'}
        external_loads: {type: string, contentMediaType: text/plain, description: UTF-8 text. ExternalLoads .xml (its datafile is the grf part).}
        grf: {type: string, contentMediaType: text/plain, description: UTF-8 text. The ground reaction data .mot named by the ExternalLoads datafile.}
    InducedAccelerationsMultipart:
      type: object
      additionalProperties: false
      required: [kinematics, external_loads, grf]
      description: 'The parts of the induced positions multipart, each at most once (a missing, repeated or unknown part: 400 invalid-multipart naming the part); forces is required unless options.joint_moments. Content types as there: the options part JSON (application/json, text/plain or none), the files UTF-8 text (text/*, application/xml, application/octet-stream or none); any other 415 naming the part.'
      properties:
        options: {$ref: '#/components/schemas/InducedAccelerationsMultipartOptions'}
        model: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. The .osim (or options.model_id).'}
        actuators: {type: string, contentMediaType: text/plain, description: UTF-8 text. CMC/RRA actuator .xml.}
        kinematics: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. q .sto/.mot (e.g. CMC Kinematics_q.sto, or the IK .mot alone: then u and u̇ are derived from it, see options.filter).'}
        speeds: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. u .sto on the same grid (with accelerations, or neither).'}
        accelerations: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. du/dt .sto on the same grid (with speeds, or neither).'}
        forces: {type: string, contentMediaType: text/plain, description: 'UTF-8 text. Actuator forces .sto (N, N·m), e.g. Actuation_force.sto; required unless options.joint_moments.'}
        external_loads: {type: string, contentMediaType: text/plain, description: UTF-8 text. ExternalLoads .xml (its datafile is the grf part).}
        grf: {type: string, contentMediaType: text/plain, description: UTF-8 text. The ground reaction data .mot named by the ExternalLoads datafile.}
    InducedPositionsResult:
      type: object
      description: The CLI `analyze` document. Rotational results in deg, translational in m (see method.units).
      required: [generator, method, coordinates, joint_moment_decomposition, events, processing, warnings, computed_by]
      properties:
        generator: {type: object}
        method: {type: object, description: 'Integration rule, grid_s (s), t0_s, t1_s, n_frames, units.'}
        coordinates: {type: array, items: {type: string}}
        q0: {type: array, items: {type: number}, description: Coordinates at t0 (deg or m).}
        qdot0: {type: array, items: {type: number}, description: Speeds at t0 (deg/s or m/s).}
        at_t1: {type: object, description: 'Per contributor (each muscle, gravity, velocity, total), initial_velocity_term, observed, sum, residual at t1 (deg or m), per coordinate.'}
        time_series: {type: object, description: 'When asked (option time_series): the same over the frames, [frame][coordinate].'}
        grouped_at_t1: {type: object, description: 'Per focus coordinate (swing knee, hip, ankle): each group (deg).'}
        per_unit_force_at_t1: {type: object, description: Per muscle mean force (N) and induced change per N (deg/N).}
        induced_velocities: {type: object, description: 'When asked: at_t1, and time_series when the series are asked too (deg/s, m/s).'}
        reconstruction_check: {type: object, description: Coordinates whose |observed - sum| at t1 exceeds the threshold.}
        joint_moment_decomposition: {type: object, description: The same with net joint moments as contributors.}
        events: {type: object, description: 'Side, t0_s, t1_s, events found (s) and the rule.'}
        processing: {type: object}
        warnings: {type: array, items: {type: string}}
        computed_by: {$ref: '#/components/schemas/ComputedBy'}
    InducedAccelerationsResult:
      type: object
      description: 'The CLI `iaa` document: per frame, acc per contributor (rad/s², m/s²), com_acc (m/s²), constraint_reactions (N, N·m), contact_active; checks.'
      required: [generator, settings, coordinates, contributors, frames, checks, warnings, computed_by]
      properties:
        generator: {type: object}
        variant: {type: string, enum: [pathactuator, joint_moments]}
        settings: {type: object}
        coordinates: {type: array, items: {type: object}}
        contributors: {type: array, items: {type: string}}
        actuators: {type: array, items: {type: object}}
        constraint_reaction_components: {type: array, items: {type: string}}
        frames: {type: array, items: {type: object}}
        checks: {type: object}
        inverse_dynamics: {type: object}
        warnings: {type: array, items: {type: string}}
        computed_by: {$ref: '#/components/schemas/ComputedBy'}
    ComputedBy:
      type: object
      required: [software, version, model_id, model_name]
      properties:
        software: {const: gaitdecomp}
        version: {type: string}
        model_id: {type: string, description: 'The registered id, or "inline".'}
        model_name: {type: string}
    InspectRequest:
      type: object
      additionalProperties: false
      required: [osim]
      properties:
        osim: {type: string, description: The .osim document.}
        actuators_xml: {type: string, description: A CMC/RRA actuator file added to it.}
    ModelSummary:
      type: object
      required: [id, name, source, n_coordinates, n_bodies, n_muscles, total_mass_kg]
      properties:
        id: {type: string}
        name: {type: string}
        source: {type: string, description: built-in or the file it was read from.}
        n_coordinates: {type: integer}
        n_bodies: {type: integer, description: Bodies other than ground.}
        n_muscles: {type: integer}
        total_mass_kg: {type: number, description: kg.}
    ModelDescription:
      type: object
      required: [name, total_mass_kg, coordinates, bodies, joints, muscles, other_forces, ignored]
      properties:
        id: {type: [string, 'null']}
        name: {type: string}
        gravity_m_per_s2: {type: array, items: {type: number}, description: m/s².}
        total_mass_kg: {type: number}
        coordinates: {type: array, items: {type: object}, description: 'name, joint, type, unit (rad or m), range (rad or m), range_deg_or_m, default_value, locked, clamped.'}
        bodies: {type: array, items: {type: object}, description: 'name, mass_kg, mass_center_m, joint.'}
        joints: {type: array, items: {type: object}}
        muscles: {type: array, items: {type: object}, description: 'name, class, max_isometric_force_N, side (r, l or null), base_name, anatomical_group, applies_force.'}
        other_forces: {type: array, items: {type: object}}
        ignored: {type: array, items: {type: string}, description: Parts of the file that were ignored (with a reason).}
        supported: {type: boolean}
        source: {type: string}
        size_bytes: {type: integer}
    Ready:
      type: object
      required: [status]
      properties:
        status: {type: string, enum: [ready, shutting-down]}
        workers: {type: integer}
        queue_depth: {type: integer}
        queue_capacity: {type: integer}
        models: {type: integer}
    Problem:
      type: object
      description: |
        RFC 9457 problem. Kinds (type = urn:gaitdecomp:problem:<kind>): invalid-json (400), invalid-multipart (400),
        invalid-header (400: Content-Type, Content-Length, Authorization or X-Request-Id given twice),
        invalid-query (400: a query string),
        invalid-field (422: wrong type, missing or unknown field), duplicate-key (422: a key twice in one
        object, pointer to the object), invalid-model-reference, unknown-coordinate,
        unknown-body, missing-input, bad-interval, bad-option, invalid-encoding (422), the library's kinds (422):
        model-xml, model-unsupported, model-invalid, model-missing-reference, storage-file, external-loads-file,
        missing-coordinate, missing-actuator, unknown-actuator, unknown-contact-body, time-out-of-range,
        time-grids-do-not-overlap, event-not-found, invalid-groups, bad-filter, too-few-frames,
        irregular-sampling, ...; unknown-model and not-found (404),
        method-not-allowed (405), not-acceptable (406: Accept matches no media type the route answers), unsupported-media-type (415: a Content-Type, charset or encoding not accepted, of the body or of a part: part named), body-too-large and limit-exceeded (413),
        unauthorized (401: no API key), invalid-token (401: a key that is not accepted), overloaded and shutting-down (503), deadline-exceeded (504),
        internal-error (500).
      required: [type, title, status, detail, instance, request_id]
      properties:
        type: {type: string, format: uri}
        title: {type: string}
        status: {type: integer}
        detail: {type: string, description: What is wrong.}
        instance: {type: string, description: The request path.}
        request_id: {type: string}
        pointer: {type: string, description: JSON pointer (RFC 6901) into the body or the part.}
        part: {type: string, description: The multipart part concerned.}
        line: {type: integer, description: 1-based line in that part's file (or in the JSON body).}
        position: {type: integer, description: Character position in the JSON line.}
        column: {type: string, description: The storage column (series) concerned.}
        element: {type: string, description: The XML element concerned.}
        hint: {type: string, description: How to fix it.}
  examples:
    standing_positions:
      value: {"model": {"id": "gaitdecomp-default-23dof"}, "kinematics": {"time_s": [0.0, 0.01, 0.02], "angle_unit": "rad", "coordinates": {"pelvis_tilt": [0.0, 0.0, 0.0], "pelvis_list": [0.0, 0.0, 0.0], "pelvis_rotation": [0.0, 0.0, 0.0], "pelvis_tx": [0.0, 0.0, 0.0], "pelvis_ty": [1.018109, 1.018109, 1.018109], "pelvis_tz": [0.0, 0.0, 0.0], "hip_flexion_r": [0.0, 0.0, 0.0], "hip_adduction_r": [0.0, 0.0, 0.0], "hip_rotation_r": [0.0, 0.0, 0.0], "knee_angle_r": [0.0, 0.0, 0.0], "ankle_angle_r": [0.0, 0.0, 0.0], "subtalar_angle_r": [0.0, 0.0, 0.0], "mtp_angle_r": [0.0, 0.0, 0.0], "hip_flexion_l": [0.0, 0.0, 0.0], "hip_adduction_l": [0.0, 0.0, 0.0], "hip_rotation_l": [0.0, 0.0, 0.0], "knee_angle_l": [0.0, 0.0, 0.0], "ankle_angle_l": [0.0, 0.0, 0.0], "subtalar_angle_l": [0.0, 0.0, 0.0], "mtp_angle_l": [0.0, 0.0, 0.0], "lumbar_extension": [0.0, 0.0, 0.0], "lumbar_bending": [0.0, 0.0, 0.0], "lumbar_rotation": [0.0, 0.0, 0.0]}, "speeds": {"pelvis_tilt": [0.0, 0.0, 0.0], "pelvis_list": [0.0, 0.0, 0.0], "pelvis_rotation": [0.0, 0.0, 0.0], "pelvis_tx": [0.0, 0.0, 0.0], "pelvis_ty": [0.0, 0.0, 0.0], "pelvis_tz": [0.0, 0.0, 0.0], "hip_flexion_r": [0.0, 0.0, 0.0], "hip_adduction_r": [0.0, 0.0, 0.0], "hip_rotation_r": [0.0, 0.0, 0.0], "knee_angle_r": [0.0, 0.0, 0.0], "ankle_angle_r": [0.0, 0.0, 0.0], "subtalar_angle_r": [0.0, 0.0, 0.0], "mtp_angle_r": [0.0, 0.0, 0.0], "hip_flexion_l": [0.0, 0.0, 0.0], "hip_adduction_l": [0.0, 0.0, 0.0], "hip_rotation_l": [0.0, 0.0, 0.0], "knee_angle_l": [0.0, 0.0, 0.0], "ankle_angle_l": [0.0, 0.0, 0.0], "subtalar_angle_l": [0.0, 0.0, 0.0], "mtp_angle_l": [0.0, 0.0, 0.0], "lumbar_extension": [0.0, 0.0, 0.0], "lumbar_bending": [0.0, 0.0, 0.0], "lumbar_rotation": [0.0, 0.0, 0.0]}, "accelerations": {"pelvis_tilt": [0.0, 0.0, 0.0], "pelvis_list": [0.0, 0.0, 0.0], "pelvis_rotation": [0.0, 0.0, 0.0], "pelvis_tx": [0.0, 0.0, 0.0], "pelvis_ty": [0.0, 0.0, 0.0], "pelvis_tz": [0.0, 0.0, 0.0], "hip_flexion_r": [0.0, 0.0, 0.0], "hip_adduction_r": [0.0, 0.0, 0.0], "hip_rotation_r": [0.0, 0.0, 0.0], "knee_angle_r": [0.0, 0.0, 0.0], "ankle_angle_r": [0.0, 0.0, 0.0], "subtalar_angle_r": [0.0, 0.0, 0.0], "mtp_angle_r": [0.0, 0.0, 0.0], "hip_flexion_l": [0.0, 0.0, 0.0], "hip_adduction_l": [0.0, 0.0, 0.0], "hip_rotation_l": [0.0, 0.0, 0.0], "knee_angle_l": [0.0, 0.0, 0.0], "ankle_angle_l": [0.0, 0.0, 0.0], "subtalar_angle_l": [0.0, 0.0, 0.0], "mtp_angle_l": [0.0, 0.0, 0.0], "lumbar_extension": [0.0, 0.0, 0.0], "lumbar_bending": [0.0, 0.0, 0.0], "lumbar_rotation": [0.0, 0.0, 0.0]}}, "external_loads": {"time_s": [0.0, 0.005, 0.01, 0.015, 0.02, 0.025], "forces": [{"name": "right", "applied_to_body": "calcn_r", "force_expressed_in_body": "ground", "point_expressed_in_body": "ground", "force_N": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}, "point_m": {"x": [-0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [0.0865, 0.0865, 0.0865, 0.0865, 0.0865, 0.0865]}, "torque_Nm": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}}, {"name": "left", "applied_to_body": "calcn_l", "force_expressed_in_body": "ground", "point_expressed_in_body": "ground", "force_N": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}, "point_m": {"x": [-0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [-0.0865, -0.0865, -0.0865, -0.0865, -0.0865, -0.0865]}, "torque_Nm": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}}]}, "contact": {"model": "rolling", "force_threshold_N": 10, "switching_rule": "norm"}, "interval": {"from_s": 0.0, "to_s": 0.02}, "side": "r", "integration": "trapezoid", "induced_velocities": true, "residual_threshold_deg": 1.0}
    standing_positions_from_q:
      value: {"model": {"id": "gaitdecomp-default-23dof"}, "kinematics": {"time_s": [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07], "angle_unit": "rad", "coordinates": {"pelvis_tilt": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "pelvis_list": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "pelvis_rotation": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "pelvis_tx": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "pelvis_ty": [1.018109, 1.018109, 1.018109, 1.018109, 1.018109, 1.018109, 1.018109, 1.018109], "pelvis_tz": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "hip_flexion_r": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "hip_adduction_r": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "hip_rotation_r": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "knee_angle_r": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "ankle_angle_r": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "subtalar_angle_r": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "mtp_angle_r": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "hip_flexion_l": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "hip_adduction_l": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "hip_rotation_l": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "knee_angle_l": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "ankle_angle_l": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "subtalar_angle_l": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "mtp_angle_l": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "lumbar_extension": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "lumbar_bending": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "lumbar_rotation": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}}, "external_loads": {"time_s": [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08], "forces": [{"name": "right", "applied_to_body": "calcn_r", "force_expressed_in_body": "ground", "point_expressed_in_body": "ground", "force_N": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}, "point_m": {"x": [-0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [0.0865, 0.0865, 0.0865, 0.0865, 0.0865, 0.0865, 0.0865, 0.0865, 0.0865]}, "torque_Nm": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}}, {"name": "left", "applied_to_body": "calcn_l", "force_expressed_in_body": "ground", "point_expressed_in_body": "ground", "force_N": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}, "point_m": {"x": [-0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [-0.0865, -0.0865, -0.0865, -0.0865, -0.0865, -0.0865, -0.0865, -0.0865, -0.0865]}, "torque_Nm": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}}]}, "filter": {"cutoff_Hz": 8}, "contact": {"model": "rolling"}, "interval": {"from_s": 0.01, "to_s": 0.06}, "side": "r"}
    standing_accelerations:
      value: {"model": {"id": "gaitdecomp-default-23dof"}, "kinematics": {"time_s": [0.0, 0.01, 0.02], "angle_unit": "rad", "coordinates": {"pelvis_tilt": [0.0, 0.0, 0.0], "pelvis_list": [0.0, 0.0, 0.0], "pelvis_rotation": [0.0, 0.0, 0.0], "pelvis_tx": [0.0, 0.0, 0.0], "pelvis_ty": [1.018109, 1.018109, 1.018109], "pelvis_tz": [0.0, 0.0, 0.0], "hip_flexion_r": [0.0, 0.0, 0.0], "hip_adduction_r": [0.0, 0.0, 0.0], "hip_rotation_r": [0.0, 0.0, 0.0], "knee_angle_r": [0.0, 0.0, 0.0], "ankle_angle_r": [0.0, 0.0, 0.0], "subtalar_angle_r": [0.0, 0.0, 0.0], "mtp_angle_r": [0.0, 0.0, 0.0], "hip_flexion_l": [0.0, 0.0, 0.0], "hip_adduction_l": [0.0, 0.0, 0.0], "hip_rotation_l": [0.0, 0.0, 0.0], "knee_angle_l": [0.0, 0.0, 0.0], "ankle_angle_l": [0.0, 0.0, 0.0], "subtalar_angle_l": [0.0, 0.0, 0.0], "mtp_angle_l": [0.0, 0.0, 0.0], "lumbar_extension": [0.0, 0.0, 0.0], "lumbar_bending": [0.0, 0.0, 0.0], "lumbar_rotation": [0.0, 0.0, 0.0]}, "speeds": {"pelvis_tilt": [0.0, 0.0, 0.0], "pelvis_list": [0.0, 0.0, 0.0], "pelvis_rotation": [0.0, 0.0, 0.0], "pelvis_tx": [0.0, 0.0, 0.0], "pelvis_ty": [0.0, 0.0, 0.0], "pelvis_tz": [0.0, 0.0, 0.0], "hip_flexion_r": [0.0, 0.0, 0.0], "hip_adduction_r": [0.0, 0.0, 0.0], "hip_rotation_r": [0.0, 0.0, 0.0], "knee_angle_r": [0.0, 0.0, 0.0], "ankle_angle_r": [0.0, 0.0, 0.0], "subtalar_angle_r": [0.0, 0.0, 0.0], "mtp_angle_r": [0.0, 0.0, 0.0], "hip_flexion_l": [0.0, 0.0, 0.0], "hip_adduction_l": [0.0, 0.0, 0.0], "hip_rotation_l": [0.0, 0.0, 0.0], "knee_angle_l": [0.0, 0.0, 0.0], "ankle_angle_l": [0.0, 0.0, 0.0], "subtalar_angle_l": [0.0, 0.0, 0.0], "mtp_angle_l": [0.0, 0.0, 0.0], "lumbar_extension": [0.0, 0.0, 0.0], "lumbar_bending": [0.0, 0.0, 0.0], "lumbar_rotation": [0.0, 0.0, 0.0]}, "accelerations": {"pelvis_tilt": [0.0, 0.0, 0.0], "pelvis_list": [0.0, 0.0, 0.0], "pelvis_rotation": [0.0, 0.0, 0.0], "pelvis_tx": [0.0, 0.0, 0.0], "pelvis_ty": [0.0, 0.0, 0.0], "pelvis_tz": [0.0, 0.0, 0.0], "hip_flexion_r": [0.0, 0.0, 0.0], "hip_adduction_r": [0.0, 0.0, 0.0], "hip_rotation_r": [0.0, 0.0, 0.0], "knee_angle_r": [0.0, 0.0, 0.0], "ankle_angle_r": [0.0, 0.0, 0.0], "subtalar_angle_r": [0.0, 0.0, 0.0], "mtp_angle_r": [0.0, 0.0, 0.0], "hip_flexion_l": [0.0, 0.0, 0.0], "hip_adduction_l": [0.0, 0.0, 0.0], "hip_rotation_l": [0.0, 0.0, 0.0], "knee_angle_l": [0.0, 0.0, 0.0], "ankle_angle_l": [0.0, 0.0, 0.0], "subtalar_angle_l": [0.0, 0.0, 0.0], "mtp_angle_l": [0.0, 0.0, 0.0], "lumbar_extension": [0.0, 0.0, 0.0], "lumbar_bending": [0.0, 0.0, 0.0], "lumbar_rotation": [0.0, 0.0, 0.0]}}, "external_loads": {"time_s": [0.0, 0.005, 0.01, 0.015, 0.02, 0.025], "forces": [{"name": "right", "applied_to_body": "calcn_r", "force_expressed_in_body": "ground", "point_expressed_in_body": "ground", "force_N": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}, "point_m": {"x": [-0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [0.0865, 0.0865, 0.0865, 0.0865, 0.0865, 0.0865]}, "torque_Nm": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}}, {"name": "left", "applied_to_body": "calcn_l", "force_expressed_in_body": "ground", "point_expressed_in_body": "ground", "force_N": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [367.749375, 367.749375, 367.749375, 367.749375, 367.749375, 367.749375], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}, "point_m": {"x": [-0.0467, -0.0467, -0.0467, -0.0467, -0.0467, -0.0467], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [-0.0865, -0.0865, -0.0865, -0.0865, -0.0865, -0.0865]}, "torque_Nm": {"x": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "y": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0], "z": [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}}]}, "contact": {"model": "rolling"}, "interval": {"times_s": [0.01]}, "joint_moments": true}
    inspect_pendulum:
      value: {"osim": "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\"><Model name=\"pendulum\">\n<Ground name=\"ground\"/>\n<gravity>0 -9.80665 0</gravity>\n<BodySet><objects>\n  <Body name=\"link\"><mass>2</mass><mass_center>0 -0.5 0</mass_center><inertia>0.1 0.1 0.1 0 0 0</inertia></Body>\n</objects></BodySet>\n<JointSet><objects>\n  <PinJoint name=\"hinge\">\n    <socket_parent_frame>/ground</socket_parent_frame>\n    <socket_child_frame>/bodyset/link</socket_child_frame>\n    <coordinates><Coordinate name=\"theta\"><range>-3 3</range></Coordinate></coordinates>\n  </PinJoint>\n</objects></JointSet>\n<ForceSet><objects>\n  <PathActuator name=\"strap\">\n    <GeometryPath name=\"path\"><PathPointSet><objects>\n      <PathPoint name=\"p1\"><socket_parent_frame>/ground</socket_parent_frame><location>0.2 0 0</location></PathPoint>\n      <PathPoint name=\"p2\"><socket_parent_frame>/bodyset/link</socket_parent_frame><location>0 -0.3 0</location></PathPoint>\n    </objects></PathPointSet></GeometryPath>\n    <optimal_force>1</optimal_force>\n  </PathActuator>\n</objects></ForceSet>\n</Model></OpenSimDocument>"}
