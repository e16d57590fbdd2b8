openapi: 3.1.0
info:
  title: SewingLDM-serve
  description: Sewing patterns (GarmentCode specification JSON) from text, sketches
    and body measurements.
  version: 0.1.0
paths:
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
      description: 'Ready to serve generation: not until trained models are installed
        under service/models/.'
      operationId: readyz_readyz_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
        '503':
          description: Service Unavailable
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Health'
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
              description: A GarmentCode *_specification.json document
        required: true
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ValidationReport'
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
components:
  schemas:
    HTTPValidationError:
      properties:
        detail:
          items:
            $ref: '#/components/schemas/ValidationError'
          type: array
          title: Detail
      type: object
      title: HTTPValidationError
    Health:
      properties:
        status:
          type: string
          title: Status
      type: object
      required:
      - status
      title: Health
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
    ValidationError:
      properties:
        loc:
          items:
            anyOf:
            - type: string
            - type: integer
          type: array
          title: Location
        msg:
          type: string
          title: Message
        type:
          type: string
          title: Error Type
        input:
          title: Input
        ctx:
          type: object
          title: Context
      type: object
      required:
      - loc
      - msg
      - type
      title: ValidationError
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
