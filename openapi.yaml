openapi: 3.1.0
info:
  title: SewingLDM-serve
  description: 'Sewing patterns (GarmentCode specification JSON) from text, sketches
    and body measurements.


    Errors have one shape, `{"detail": ..., "problems": [{"where": ..., "what": ...}]}`
    (problems only where

    there are some). When the service is started with `API_KEY`, the pattern, generation
    and model endpoints

    need the header `X-API-Key`. Request bodies are limited to 10 MB.'
  version: 0.1.0
paths:
  /generate:
    post:
      tags:
      - generation
      summary: Generate
      description: 'Sewing patterns from a prompt and/or a sketch (front, optionally
        back) and body measurements.


        Send multipart/form-data (sketches as files, `body` as JSON text) or application/json
        (sketches in

        base64). Every input is checked before the generator runs.


        The returned pattern is the garment asked for: the parts the prompt names
        or rules out ("sleeveless", "a hood",

        "banded cuffs", "a pencil skirt") are there or absent, a draw with another
        kind of waistband or skirt than it

        names ("a straight waistband", "a godet skirt") is redrawn, and the necklines
        and lengths it names (V, round,

        scoop, curved, wavy, square or trapezoid necklines; skirt, trouser, sleeve,
        shirt and waistband lengths) are drawn

        so, on the wearer''s body. Without a prompt, the lengths are those
        the sketch reader reads off the drawing.'
      operationId: generate_generate_post
      security:
      - APIKeyHeader: []
      parameters:
      - name: format
        in: query
        required: false
        schema:
          enum:
          - json
          - svg
          - png
          type: string
          description: 'json: the specification; svg or png: a picture of the pattern'
          default: json
          title: Format
        description: 'json: the specification; svg or png: a picture of the pattern'
      - name: view
        in: query
        required: false
        schema:
          enum:
          - flat
          - front
          - back
          type: string
          description: 'picture only: panels laid out flat, or placed on the body
            from the front or back'
          default: flat
          title: View
        description: 'picture only: panels laid out flat, or placed on the body from
          the front or back'
      responses:
        '200':
          description: 'One pattern''s specification JSON, {"samples": [...]} for
            several, or a picture of the pattern (format=svg|png)'
          content:
            application/json:
              schema:
                anyOf:
                - $ref: '#/components/schemas/Specification'
                - $ref: '#/components/schemas/GeneratedSamples'
                title: Response Generate Generate Post
            image/svg+xml:
              schema:
                type: string
            image/png:
              schema:
                type: string
                format: binary
          headers:
            X-Seed:
              description: 'the seed used: the same seed and inputs give the same
                bytes'
              schema:
                type: integer
        '401':
          description: A missing or wrong X-API-Key (only when the service is started
            with API_KEY)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: The request body is larger than 10 MB
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '415':
          description: The body is not multipart/form-data, application/json or application/x-www-form-urlencoded
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: 'The request is invalid: each problem with where it is and
            what is wrong'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: A model this request needs is not loaded, or the service is
            busy (then with Retry-After)
          headers:
            Retry-After:
              description: seconds to wait, when the service is busy
              schema:
                type: integer
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '504':
          description: The request did not finish within the request timeout
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
      requestBody:
        required: true
        content:
          multipart/form-data:
            schema:
              $ref: '#/components/schemas/GenerateFormRequest'
            encoding:
              sketch:
                contentType: image/png, image/jpeg
              sketch_back:
                contentType: image/png, image/jpeg
          application/json:
            schema:
              $ref: '#/components/schemas/GenerateJSONRequest'
          application/x-www-form-urlencoded:
            schema:
              $ref: '#/components/schemas/GenerateFormRequest'
  /validate:
    post:
      tags:
      - patterns
      summary: Validate
      description: 'Check a pattern: every problem with where it is and what is wrong.'
      operationId: validate_validate_post
      requestBody:
        content:
          application/json:
            schema:
              additionalProperties: true
              type: object
              title: Specification
              description: 'A GarmentCode specification: what a *_specification.json
                file holds'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ValidationReport'
        '401':
          description: A missing or wrong X-API-Key (only when the service is started
            with API_KEY)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: The request body is larger than 10 MB
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: 'The request is invalid: each problem with where it is and
            what is wrong'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: A model this request needs is not loaded, or the service is
            busy (then with Retry-After)
          headers:
            Retry-After:
              description: seconds to wait, when the service is busy
              schema:
                type: integer
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '504':
          description: The request did not finish within the request timeout
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
      security:
      - APIKeyHeader: []
  /encode:
    post:
      tags:
      - patterns
      summary: Encode
      description: 'A valid pattern -> its latent codes under the auto-encoder (an
        invalid one: 422 with its problems).'
      operationId: encode_encode_post
      parameters:
      - name: search_steps
        in: query
        required: false
        schema:
          type: integer
          maximum: 200
          minimum: 0
          description: 'Steps of the code search that improves the encoder''s codes against
            the decoder, about 4 ms each on 2 cores; the searched codes are returned only
            where they decode closer to the pattern. 0: the encoder''s codes alone, within
            a few ms. On the validation split (auto-encoder 1.6.1), 50 steps bring Panel
            L2 from 1.20 to 0.76 cm.'
          default: 0
          title: Search Steps
        description: 'Steps of the code search that improves the encoder''s codes against
          the decoder, about 4 ms each on 2 cores; the searched codes are returned only
          where they decode closer to the pattern. 0: the encoder''s codes alone, within
          a few ms. On the validation split (auto-encoder 1.6.1), 50 steps bring Panel L2
          from 1.20 to 0.76 cm.'
      - name: move_steps
        in: query
        required: false
        schema:
          type: integer
          maximum: 400
          minimum: 0
          description: 'Moves of one code value by one level after the search, tried in
            the order the decoder''s gradient ranks them and kept where they lower its loss,
            about 4 ms each; returned only where they decode closer. On the validation split,
            50 steps and 100 moves: Panel L2 0.69 cm; 200 steps and 400 moves: 0.59 cm.'
          default: 0
          title: Move Steps
        description: 'Moves of one code value by one level after the search, tried in the
          order the decoder''s gradient ranks them and kept where they lower its loss, about
          4 ms each; returned only where they decode closer. On the validation split, 50
          steps and 100 moves: Panel L2 0.69 cm; 200 steps and 400 moves: 0.59 cm.'
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/Specification'
              description: 'A GarmentCode specification: what a *_specification.json
                file holds'
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/EncodeResponse'
        '401':
          description: A missing or wrong X-API-Key (only when the service is started
            with API_KEY)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: The request body is larger than 10 MB
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: 'The request is invalid: each problem with where it is and
            what is wrong'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: A model this request needs is not loaded, or the service is
            busy (then with Retry-After)
          headers:
            Retry-After:
              description: seconds to wait, when the service is busy
              schema:
                type: integer
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '504':
          description: The request did not finish within the request timeout
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
      security:
      - APIKeyHeader: []
  /decode:
    post:
      tags:
      - patterns
      summary: Decode
      description: A latent -> a repaired, valid pattern in one piece; one still invalid
        after repair is never returned (422, its problems).
      operationId: decode_decode_post
      security:
      - APIKeyHeader: []
      parameters:
      - name: format
        in: query
        required: false
        schema:
          enum:
          - json
          - svg
          - png
          type: string
          description: 'json: the specification; svg or png: a picture of the pattern'
          default: json
          title: Format
        description: 'json: the specification; svg or png: a picture of the pattern'
      - name: view
        in: query
        required: false
        schema:
          enum:
          - flat
          - front
          - back
          type: string
          description: 'picture only: panels laid out flat, or placed on the body
            from the front or back'
          default: flat
          title: View
        description: 'picture only: panels laid out flat, or placed on the body from
          the front or back'
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/DecodeRequest'
      responses:
        '200':
          description: 'The decoded pattern: specification JSON, or its picture (format=svg|png)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Specification'
            image/svg+xml:
              schema:
                type: string
            image/png:
              schema:
                type: string
                format: binary
        '401':
          description: A missing or wrong X-API-Key (only when the service is started
            with API_KEY)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '413':
          description: The request body is larger than 10 MB
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '422':
          description: 'The request is invalid: each problem with where it is and
            what is wrong'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: A model this request needs is not loaded, or the service is
            busy (then with Retry-After)
          headers:
            Retry-After:
              description: seconds to wait, when the service is busy
              schema:
                type: integer
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '504':
          description: The request did not finish within the request timeout
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
  /v1/models:
    get:
      tags:
      - models
      summary: List Models
      description: 'The loaded models: name, version, sha256 of each file, latent
        shape and the conditions each takes.'
      operationId: list_models_v1_models_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelList'
        '401':
          description: A missing or wrong X-API-Key (only when the service is started
            with API_KEY)
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
        '503':
          description: A model this request needs is not loaded, or the service is
            busy (then with Retry-After)
          headers:
            Retry-After:
              description: seconds to wait, when the service is busy
              schema:
                type: integer
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ErrorResponse'
      security:
      - APIKeyHeader: []
  /livez:
    get:
      tags:
      - health
      summary: Livez
      description: The process is up.
      operationId: livez_livez_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
  /readyz:
    get:
      tags:
      - health
      summary: Readyz
      description: 'Ready once the auto-encoder is loaded: the models loaded, and
        why any other is not.'
      operationId: readyz_readyz_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
        '503':
          description: The auto-encoder is not loaded
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
  /metrics:
    get:
      tags:
      - health
      summary: Metrics
      description: Prometheus metrics of this worker process (each of WORKERS processes
        has its own).
      operationId: metrics_metrics_get
      responses:
        '200':
          description: Successful Response
          content:
            text/plain; version=0.0.4; charset=utf-8:
              schema:
                type: string
  /:
    get:
      tags:
      - demo
      summary: Demo
      description: 'The demo page: prompt, sketch upload and body measurements in,
        the generated pattern''s SVG (or the errors) out.'
      operationId: demo__get
      responses:
        '200':
          description: Successful Response
          content:
            text/html:
              schema:
                type: string
components:
  schemas:
    BodyMeasurementsIn:
      additionalProperties: false
      description: 'Body measurements in cm and degrees, under GarmentCode''s names.
        Any subset may be given: the others are estimated from the given ones. Values
        given together must describe one body (e.g. back_width is about half of bust,
        waist / hips is within 0.55-1.2).'
      properties:
        waist:
          anyOf:
          - maximum: 160
            minimum: 50
            type: number
          - type: 'null'
          default: null
          description: Waist circumference, about midway between the ribs and the
            hip bones, in cm. Range 50-160 (very slim to severely obese adult waists);
            mean body 84.3338.
          title: Waist
        bust:
          anyOf:
          - maximum: 160
            minimum: 65
            type: number
          - type: 'null'
          default: null
          description: Bust (chest) circumference through the bust points, in cm.
            Range 65-160 (adult chests from very slim to obese); mean body 99.8407.
          title: Bust
        underbust:
          anyOf:
          - maximum: 150
            minimum: 55
            type: number
          - type: 'null'
          default: null
          description: Circumference right below the bust, in cm. Range 55-150 (adult
            rib cages; a little under the bust range); mean body 86.2455.
          title: Underbust
        hips:
          anyOf:
          - maximum: 170
            minimum: 70
            type: number
          - type: 'null'
          default: null
          description: Hip circumference through the bum points, in cm. Range 70-170
            (adult hips from very slim to obese); mean body 103.478.
          title: Hips
        leg_circ:
          anyOf:
          - maximum: 95
            minimum: 35
            type: number
          - type: 'null'
          default: null
          description: Circumference of the thickest part of one thigh, in cm. Range
            35-95 (adult thighs from very slim to obese); mean body 60.2039.
          title: Leg Circ
        wrist:
          anyOf:
          - maximum: 26
            minimum: 12
            type: number
          - type: 'null'
          default: null
          description: Wrist circumference, thinnest part of the arm at the root of
            the hand, in cm. Range 12-26 (adult wrists; up to 26 keeps GarmentCode's
            m_smpl_average_A40 (25)); mean body 16.5945.
          title: Wrist
        waist_back_width:
          anyOf:
          - maximum: 80
            minimum: 22
            type: number
          - type: 'null'
          default: null
          description: Back part of the waist circumference, balance line to balance
            line, in cm. Range 22-80 (about half of the waist range); mean body 39.1358.
          title: Waist Back Width
        back_width:
          anyOf:
          - maximum: 80
            minimum: 28
            type: number
          - type: 'null'
          default: null
          description: Back part of the bust circumference, balance line to balance
            line, in cm. Range 28-80 (about half of the bust range); mean body 47.6761.
          title: Back Width
        hip_back_width:
          anyOf:
          - maximum: 90
            minimum: 35
            type: number
          - type: 'null'
          default: null
          description: Back part of the hip circumference, balance line to balance
            line, in cm. Range 35-90 (about half of the hip range); mean body 54.8237.
          title: Hip Back Width
        neck_w:
          anyOf:
          - maximum: 30
            minimum: 12
            type: number
          - type: 'null'
          default: null
          description: Width of the neck base, measured on the back from balance line
            to balance line, in cm. Range 12-30 (adult neck bases, slim women to heavy
            men); mean body 18.9328.
          title: Neck W
        waist_line:
          anyOf:
          - maximum: 55
            minimum: 25
            type: number
          - type: 'null'
          default: null
          description: Nape of the neck to the waist on the back, along the body surface,
            in cm. Range 25-55 (adult back waist lengths); mean body 36.8913.
          title: Waist Line
        waist_over_bust_line:
          anyOf:
          - maximum: 60
            minimum: 28
            type: number
          - type: 'null'
          default: null
          description: Neck base to the waist line in front, over the bust point,
            as a tape measure, in cm. Range 28-60 (adult front waist lengths, flat
            to full busts); mean body 40.5603.
          title: Waist Over Bust Line
        bust_line:
          anyOf:
          - maximum: 40
            minimum: 15
            type: number
          - type: 'null'
          default: null
          description: Shoulder level to the bust points along the front (part of
            waist_over_bust_line), in cm. Range 15-40 (adult shoulder-to-bust-point
            lengths); mean body 25.6947.
          title: Bust Line
        arm_length:
          anyOf:
          - maximum: 85
            minimum: 40
            type: number
          - type: 'null'
          default: null
          description: Shoulder to wrist, in cm. Range 40-85 (adult arms are 45-65;
            up to 85 keeps the f/m_smpl_average_A40 bodies (80, a longer convention));
            mean body 53.9697.
          title: Arm Length
        height:
          anyOf:
          - maximum: 210
            minimum: 140
            type: number
          - type: 'null'
          default: null
          description: Stature, feet to the top of the head, in cm. Range 140-210
            (adult statures, beyond the 0.1st female to 99.9th male percentile); mean
            body 171.99.
          title: Height
        head_l:
          anyOf:
          - maximum: 35
            minimum: 18
            type: number
          - type: 'null'
          default: null
          description: Nape of the neck to the top of the head, straight line, in
            cm. Range 18-35 (adult head-and-neck heights); mean body 26.3262.
          title: Head L
        shoulder_w:
          anyOf:
          - maximum: 55
            minimum: 25
            type: number
          - type: 'null'
          default: null
          description: Outer end of the left collarbone to the outer end of the right
            one, in cm. Range 25-55 (adult shoulder breadths, narrow women to broad
            men); mean body 36.4568.
          title: Shoulder W
        armscye_depth:
          anyOf:
          - maximum: 24
            minimum: 8
            type: number
          - type: 'null'
          default: null
          description: Shoulder to the bottom of the underarm pit, on the back, in
            cm. Range 8-24 (adult armhole depths; GarmentCode's SMPL bodies use 15-17.5);
            mean body 12.8679.
          title: Armscye Depth
        bust_points:
          anyOf:
          - maximum: 30
            minimum: 10
            type: number
          - type: 'null'
          default: null
          description: Distance between the two bust points, in cm. Range 10-30 (adult
            bust-point spans, men to full-busted women); mean body 16.9463.
          title: Bust Points
        hips_line:
          anyOf:
          - maximum: 40
            minimum: 10
            type: number
          - type: 'null'
          default: null
          description: Vertical distance from the waist level to the hip level, in
            cm. Range 10-40 (adult waist-to-hip depths); mean body 23.4837.
          title: Hips Line
        bum_points:
          anyOf:
          - maximum: 30
            minimum: 10
            type: number
          - type: 'null'
          default: null
          description: Distance between the two peak points of the buttocks, in cm.
            Range 10-30 (adult buttock-peak spans); mean body 18.2342.
          title: Bum Points
        crotch_hip_diff:
          anyOf:
          - maximum: 20
            minimum: 3
            type: number
          - type: 'null'
          default: null
          description: Vertical distance from the hip level down to the crotch, in
            cm. Range 3-20 (adult hip-to-crotch depths); mean body 8.81363.
          title: Crotch Hip Diff
        vert_bust_line:
          anyOf:
          - maximum: 35
            minimum: 12
            type: number
          - type: 'null'
          default: null
          description: Vertical distance from the nape of the neck down to the bust
            level, in cm. Range 12-35 (adult nape-to-bust heights); mean body 21.1388.
          title: Vert Bust Line
        hip_inclination:
          anyOf:
          - maximum: 30
            minimum: 0
            type: number
          - type: 'null'
          default: null
          description: Waist-to-hip angle of the body side; 0 is a vertical side,
            in degrees. Range 0-30 (straight (0) to strongly flared sides); mean body
            9.86489.
          title: Hip Inclination
        shoulder_incl:
          anyOf:
          - maximum: 40
            minimum: 5
            type: number
          - type: 'null'
          default: null
          description: Slope of the line from the neck base to the end of the collarbone,
            in degrees. Range 5-40 (square to steeply sloping shoulders; the SMPL
            bodies use 10); mean body 21.6777.
          title: Shoulder Incl
        arm_pose_angle:
          anyOf:
          - maximum: 60
            minimum: 30
            type: number
          - type: 'null'
          default: null
          description: Arm pose at the shoulder joint of the body mesh, used to place
            sleeves, in degrees. Range 30-60 (A-poses; GarmentCode's body meshes are
            posed at 40-46); mean body 45.483.
          title: Arm Pose Angle
      title: BodyMeasurementsIn
      type: object
    CircleCurvature:
      properties:
        type:
          type: string
          const: circle
          title: Type
        params:
          prefixItems:
          - type: number
          - type: integer
            maximum: 1.0
            minimum: 0.0
          - type: integer
            maximum: 1.0
            minimum: 0.0
          type: array
          maxItems: 3
          minItems: 3
          title: Params
      additionalProperties: true
      type: object
      required:
      - type
      - params
      title: CircleCurvature
      description: 'A circular arc: [radius in cm, large_arc flag, right flag (the
        arc bulges to the right of start->end)].'
    CubicCurvature:
      properties:
        type:
          type: string
          const: cubic
          title: Type
        params:
          prefixItems:
          - prefixItems:
            - type: number
            - type: number
            type: array
            maxItems: 2
            minItems: 2
          - prefixItems:
            - type: number
            - type: number
            type: array
            maxItems: 2
            minItems: 2
          type: array
          maxItems: 2
          minItems: 2
          title: Params
      additionalProperties: true
      type: object
      required:
      - type
      - params
      title: CubicCurvature
      description: Two Bezier control points in the same relative coordinates as the
        quadratic one.
    DecodeRequest:
      properties:
        latent:
          items:
            items:
              type: number
            type: array
          type: array
          title: Latent
          description: tokens x dims; values are rounded to the code grid and clipped
            to [-1, 1]
      additionalProperties: false
      type: object
      required:
      - latent
      title: DecodeRequest
      description: A latent of the auto-encoder's shape (`latent_shape` of GET /v1/models),
        finite values.
    Edge:
      properties:
        endpoints:
          prefixItems:
          - type: integer
          - type: integer
          type: array
          maxItems: 2
          minItems: 2
          title: Endpoints
        curvature:
          anyOf:
          - oneOf:
            - $ref: '#/components/schemas/QuadraticCurvature'
            - $ref: '#/components/schemas/CubicCurvature'
            - $ref: '#/components/schemas/CircleCurvature'
            discriminator:
              propertyName: type
              mapping:
                circle: '#/components/schemas/CircleCurvature'
                cubic: '#/components/schemas/CubicCurvature'
                quadratic: '#/components/schemas/QuadraticCurvature'
          - type: 'null'
          title: Curvature
        label:
          anyOf:
          - type: string
          - type: 'null'
          title: Label
      additionalProperties: true
      type: object
      required:
      - endpoints
      title: Edge
      description: An edge between two vertices of its panel; straight when it has
        no curvature.
    EncodeResponse:
      properties:
        latent:
          items:
            items:
              type: number
            type: array
          type: array
          title: Latent
        shape:
          prefixItems:
          - type: integer
          - type: integer
          type: array
          maxItems: 2
          minItems: 2
          title: Shape
        search_steps:
          type: integer
          title: Search Steps
          description: 'the steps of the code search asked for (0: the encoder''s codes)'
        move_steps:
          type: integer
          title: Move Steps
          description: the moves of single code values asked for after the search
          default: 0
        model:
          $ref: '#/components/schemas/ModelRef'
      type: object
      required:
      - latent
      - shape
      - search_steps
      - model
      title: EncodeResponse
      description: 'A pattern''s latent codes: `shape[0]` tokens of `shape[1]` values, each
        on the FSQ grid in [-1, 1].'
    ErrorResponse:
      properties:
        detail:
          type: string
          title: Detail
        problems:
          anyOf:
          - items:
              $ref: '#/components/schemas/ProblemOut'
            type: array
          - type: 'null'
          title: Problems
      type: object
      required:
      - detail
      title: ErrorResponse
      description: 'Every 4xx and 5xx body: what went wrong, and for 422 the problems
        one by one.'
    GenerateFormRequest:
      additionalProperties: false
      description: '/generate as multipart/form-data: the sketches as files, `body`
        as a JSON text.'
      properties:
        prompt:
          anyOf:
          - maxLength: 1000
            type: string
          - type: 'null'
          default: null
          description: what to make, in English
          title: Prompt
        body:
          anyOf:
          - type: string
          - type: 'null'
          default: null
          description: 'a JSON object of body measurements in cm, e.g. {"height":
            170, "waist": 70}'
          title: Body
        seed:
          anyOf:
          - maximum: 4294967295
            minimum: 0
            type: integer
          - type: 'null'
          default: null
          description: random seed; chosen and returned in X-Seed when absent
          title: Seed
        steps:
          default: 12
          description: diffusion sampling steps
          maximum: 50
          minimum: 1
          title: Steps
          type: integer
        guidance:
          default: 2.5
          description: classifier-free guidance scale; with a sketch and no prompt, the guidance toward the sketch is 2.33 times this
          maximum: 20.0
          minimum: 0.0
          title: Guidance
          type: number
        num_samples:
          default: 1
          description: patterns to generate
          maximum: 4
          minimum: 1
          title: Num Samples
          type: integer
        grade:
          default: true
          description: 're-size each pattern to `body` by grading, as a pattern maker
            grades a size, where the installed generator draws for the mean body;
            false: its own draw'
          title: Grade
          type: boolean
        sketch:
          anyOf:
          - format: binary
            type: string
          - type: 'null'
          default: null
          description: PNG or JPEG file, front view
          title: Sketch
        sketch_back:
          anyOf:
          - format: binary
            type: string
          - type: 'null'
          default: null
          description: PNG or JPEG file, back view
          title: Sketch Back
      title: GenerateFormRequest
      type: object
    GenerateJSONRequest:
      additionalProperties: false
      description: '/generate as application/json: the sketches base64-encoded (a
        `data:image/...;base64,` prefix is allowed).'
      properties:
        prompt:
          anyOf:
          - maxLength: 1000
            type: string
          - type: 'null'
          default: null
          description: what to make, in English
          title: Prompt
        body:
          anyOf:
          - $ref: '#/components/schemas/BodyMeasurementsIn'
          - type: 'null'
          default: null
          description: body measurements in cm (angles in degrees), any subset
        seed:
          anyOf:
          - maximum: 4294967295
            minimum: 0
            type: integer
          - type: 'null'
          default: null
          description: random seed; chosen and returned in X-Seed when absent
          title: Seed
        steps:
          default: 12
          description: diffusion sampling steps
          maximum: 50
          minimum: 1
          title: Steps
          type: integer
        guidance:
          default: 2.5
          description: classifier-free guidance scale; with a sketch and no prompt, the guidance toward the sketch is 2.33 times this
          maximum: 20.0
          minimum: 0.0
          title: Guidance
          type: number
        num_samples:
          default: 1
          description: patterns to generate
          maximum: 4
          minimum: 1
          title: Num Samples
          type: integer
        grade:
          default: true
          description: 're-size each pattern to `body` by grading, as a pattern maker
            grades a size, where the installed generator draws for the mean body;
            false: its own draw'
          title: Grade
          type: boolean
        sketch:
          anyOf:
          - maxLength: 10485760
            type: string
          - type: 'null'
          default: null
          description: PNG or JPEG, front view, base64
          title: Sketch
        sketch_back:
          anyOf:
          - maxLength: 10485760
            type: string
          - type: 'null'
          default: null
          description: PNG or JPEG, back view, base64
          title: Sketch Back
      title: GenerateJSONRequest
      type: object
    GeneratedSamples:
      properties:
        samples:
          items:
            $ref: '#/components/schemas/Specification'
          type: array
          title: Samples
      type: object
      required:
      - samples
      title: GeneratedSamples
      description: More than one generated pattern (num_samples > 1), in sample order.
    Health:
      properties:
        status:
          type: string
          title: Status
      type: object
      required:
      - status
      title: Health
    ModelInfo:
      properties:
        name:
          type: string
          title: Name
        version:
          type: string
          title: Version
        sha256:
          additionalProperties:
            type: string
          type: object
          title: Sha256
          description: file role -> sha256 of the file
        latent_shape:
          anyOf:
          - items:
              type: integer
            type: array
          - type: 'null'
          title: Latent Shape
          description: (tokens, dims) of the pattern latent
        conditions:
          items:
            type: string
          type: array
          title: Conditions
          description: inputs the model is conditioned on
      additionalProperties: true
      type: object
      required:
      - name
      - version
      title: ModelInfo
      description: 'A loaded model: what it is, the files it was loaded from and what
        it is conditioned on.'
    ModelList:
      properties:
        models:
          items:
            $ref: '#/components/schemas/ModelInfo'
          type: array
          title: Models
      type: object
      required:
      - models
      title: ModelList
    ModelRef:
      properties:
        name:
          type: string
          title: Name
        version:
          type: string
          title: Version
      type: object
      required:
      - name
      - version
      title: ModelRef
      description: Which model produced a result.
    Panel:
      properties:
        translation:
          prefixItems:
          - type: number
          - type: number
          - type: number
          type: array
          maxItems: 3
          minItems: 3
          title: Translation
        rotation:
          prefixItems:
          - type: number
          - type: number
          - type: number
          type: array
          maxItems: 3
          minItems: 3
          title: Rotation
        vertices:
          items:
            prefixItems:
            - type: number
            - type: number
            type: array
            maxItems: 2
            minItems: 2
          type: array
          title: Vertices
        edges:
          items:
            $ref: '#/components/schemas/Edge'
          type: array
          title: Edges
        label:
          anyOf:
          - type: string
          - type: 'null'
          title: Label
      additionalProperties: true
      type: object
      required:
      - translation
      - rotation
      - vertices
      - edges
      title: Panel
      description: 'A flat piece of fabric: a closed loop of edges in the panel''s
        2D frame, placed in 3D by rotation and translation.'
    Pattern:
      properties:
        panels:
          additionalProperties:
            $ref: '#/components/schemas/Panel'
          type: object
          title: Panels
        stitches:
          items:
            anyOf:
            - prefixItems:
              - $ref: '#/components/schemas/StitchSide'
              - $ref: '#/components/schemas/StitchSide'
              type: array
              maxItems: 2
              minItems: 2
            - prefixItems:
              - $ref: '#/components/schemas/StitchSide'
              - $ref: '#/components/schemas/StitchSide'
              - type: string
                const: right_wrong
              type: array
              maxItems: 3
              minItems: 3
          type: array
          title: Stitches
        panel_order:
          items:
            type: string
          type: array
          title: Panel Order
      additionalProperties: true
      type: object
      required:
      - panels
      title: Pattern
      description: Panels by name, the stitches that join their edges, and GarmentCode's
        panel order.
    ProblemOut:
      properties:
        where:
          type: string
          title: Where
        what:
          type: string
          title: What
      type: object
      required:
      - where
      - what
      title: ProblemOut
      description: 'One thing wrong with a request: where (a dotted path into it)
        and what.'
    QuadraticCurvature:
      properties:
        type:
          type: string
          const: quadratic
          title: Type
        params:
          prefixItems:
          - prefixItems:
            - type: number
            - type: number
            type: array
            maxItems: 2
            minItems: 2
          type: array
          maxItems: 1
          minItems: 1
          title: Params
      additionalProperties: true
      type: object
      required:
      - type
      - params
      title: QuadraticCurvature
      description: 'One Bezier control point, relative to the edge: (fraction along
        start->end, fraction of length along the left normal).'
    Readiness:
      properties:
        status:
          type: string
          enum:
          - ready
          - not ready
          title: Status
        models:
          items:
            $ref: '#/components/schemas/ModelRef'
          type: array
          title: Models
        unavailable:
          additionalProperties:
            type: string
          type: object
          title: Unavailable
          description: model name -> why it is not loaded
      type: object
      required:
      - status
      - models
      - unavailable
      title: Readiness
      description: 'Whether the service can serve: the models loaded, and why any
        other is not.'
    Specification:
      properties:
        pattern:
          $ref: '#/components/schemas/Pattern'
        parameters:
          additionalProperties: true
          type: object
          title: Parameters
        parameter_order:
          items: {}
          type: array
          title: Parameter Order
        properties:
          additionalProperties: true
          type: object
          title: Properties
      additionalProperties: true
      type: object
      required:
      - pattern
      title: Specification
      description: A whole `*_specification.json` document.
    StitchSide:
      properties:
        panel:
          type: string
          title: Panel
        edge:
          type: integer
          title: Edge
      additionalProperties: true
      type: object
      required:
      - panel
      - edge
      title: StitchSide
      description: 'One side of a stitch: an edge of a panel.'
    ValidationReport:
      properties:
        valid:
          type: boolean
          title: Valid
        problems:
          items:
            $ref: '#/components/schemas/ProblemOut'
          type: array
          title: Problems
      type: object
      required:
      - valid
      - problems
      title: ValidationReport
  securitySchemes:
    APIKeyHeader:
      type: apiKey
      description: needed only when the service is started with API_KEY set
      in: header
      name: X-API-Key
tags:
- name: generation
  description: Patterns from a prompt, sketches and body measurements
- name: patterns
  description: Validation and the pattern auto-encoder (pattern <-> latent)
- name: models
  description: The loaded models
- name: health
  description: Liveness, readiness and Prometheus metrics
- name: demo
  description: A demo page
