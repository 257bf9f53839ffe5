openapi: 3.1.0
info:
  title: Screener screening API
  version: "1"
  description: >
    Turn-by-turn MCI screening sessions served from a trained bundle
    (docs/server.md). JSON in and out; errors are RFC 9457 problem+json.
    Every /v1 route needs `Authorization: Bearer <token>` (the scheme in any
    case, then one or more spaces); a clinician sees only the sessions
    created with their token (another's id is 404), an admin sees all.
    Failed authentications are limited per remote address: after 20 unknown
    or revoked tokens (refilled at one per 5 s) every /v1 request from that
    address gets 429 with Retry-After. Request bodies are JSON objects: a
    duplicate key, a number out of range, invalid UTF-8 or malformed JSON
    is 400 (the detail names the field, or gives the byte offset). String
    lengths (maxLength) count characters (Unicode code points), not bytes.
    A request body with another Content-Type than application/json is 415.
    HEAD is answered wherever GET is (same status and headers, no body); a
    method a path does not take is 405 with Allow.
  license:
    name: Proprietary
    identifier: LicenseRef-Screener-Proprietary
  contact:
    name: Screener maintainers
    url: https://screener.invalid/
servers:
  - url: http://127.0.0.1:8080
    description: screener-server with its default --listen (docs/server.md)
tags:
  - name: web
    description: The clinician's web page (no token needed).
  - name: operations
    description: Probes and metrics for operators (no token needed).
  - name: catalogue
    description: What the loaded bundle asks and how it was trained.
  - name: sessions
    description: Screening sessions, their transcripts and their end.
  - name: turns
    description: The turn protocol of a session (question, answer, prediction).
  - name: administration
    description: Operations on stored data that only an admin token may call.
security:
  - bearer: []
paths:
  /:
    get:
      operationId: getPage
      tags: [web]
      security: []
      summary: The clinician's web page (client/web; docs/web.md)
      description: >
        index.html of the built page, with a strict Content-Security-Policy,
        X-Content-Type-Options nosniff, Referrer-Policy no-referrer and
        Cache-Control no-cache. 404 when the server runs without a page.
      responses:
        "200":
          description: The page.
          content:
            text/html: {}
        "404": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /assets/{file}:
    parameters:
      - {name: file, in: path, required: true, schema: {type: string, pattern: "^[A-Za-z0-9._-]+$"}}
    get:
      operationId: getPageAsset
      tags: [web]
      security: []
      summary: A file of the web page (scripts and styles, content-hashed names)
      description: Cached for a year (immutable) when the name carries a content hash.
      responses:
        "200":
          description: The file, with its content type and the page's security headers.
        "404": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /healthz:
    get:
      operationId: getHealth
      tags: [operations]
      security: []
      summary: Liveness
      description: "200 while the process is up; needs no token and is served at the connection cap (a HEAD is enough for a probe)."
      responses:
        "200":
          description: The process is up.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Health"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /readyz:
    get:
      operationId: getReadiness
      tags: [operations]
      security: []
      summary: Readiness (bundle loaded, store writable)
      description: >
        503 when the store's probe write fails, or when a write of a turn,
        session or end failed within the last 10 s and none has succeeded
        since (a full disk can take the probe's one row but not a turn). The
        detail names no file. Served from a small reserve of connections
        over --max-connections, as /healthz is.
      responses:
        "200":
          description: Ready.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Ready"}
        "503": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /metrics:
    get:
      operationId: getMetrics
      tags: [operations]
      security: []
      summary: Prometheus metrics (text exposition format 0.0.4, or OpenMetrics 1.0)
      description: "Prometheus text exposition format 0.0.4, or OpenMetrics 1.0 when Accept lists application/openmetrics-text with a q above 0; needs no token, so keep the port internal or restrict /metrics in a proxy (docs/server.md)."
      responses:
        "200":
          description: >
            Requests by method, route and code, latency histograms, the
            build, open sessions and the process_* metrics.
          headers:
            Vary:
              description: Always "Accept" (the format follows it).
              schema: {type: string}
          content:
            text/plain; version=0.0.4; charset=utf-8:
              schema: {type: string}
            application/openmetrics-text; version=1.0.0; charset=utf-8:
              schema: {type: string}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /v1/questions:
    get:
      operationId: listQuestions
      tags: [catalogue]
      summary: The question catalogue
      description: "Every question of the catalogue the bundle was trained with, in catalogue order."
      responses:
        "200":
          description: Every question.
          content:
            application/json:
              schema:
                type: object
                required: [questions]
                additionalProperties: false
                properties:
                  questions:
                    type: array
                    items: {$ref: "#/components/schemas/Question"}
        "401": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /v1/model:
    get:
      operationId: getModel
      tags: [catalogue]
      summary: The bundle manifest (schema/bundle-manifest.schema.json)
      description: >
        The manifest.json of the loaded bundle as screener-lab train wrote
        it: format, seed, training corpus, served policy, stop rule and the
        participants that simulated sessions may use.
      responses:
        "200":
          description: The manifest.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/BundleManifest"}
        "401": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /v1/sessions:
    post:
      operationId: createSession
      tags: [sessions]
      summary: Start a screening session
      description: "Opens a live session (answers typed by the clinician) or a simulated one (a participant of the bundle answers); the body gives the greeting to ask first."
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/CreateSession"}
      responses:
        "201":
          description: Created; Location gives the session URL.
          headers:
            Location:
              description: The new session's path, /v1/sessions/{session_id}.
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/SessionCreated"}
        "400": {$ref: "#/components/responses/Problem"}
        "401": {$ref: "#/components/responses/Problem"}
        "413": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
    get:
      operationId: listSessions
      tags: [sessions]
      summary: The caller's sessions (all for an admin), oldest first
      description: "One page of the caller's sessions (every session for an admin), oldest first; follow `next` until it is null."
      parameters:
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 100, default: 20}}
        - {name: after, in: query, description: the `next` cursor of the previous page, schema: {type: string}}
      responses:
        "200":
          description: One page.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/SessionList"}
        "400": {$ref: "#/components/responses/Problem"}
        "401": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /v1/sessions/{id}:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      operationId: getSession
      tags: [sessions]
      summary: A session with its transcript and state
      description: "The session's summary, transcript, running prediction and pending question; another clinician's session is 404."
      responses:
        "200":
          description: The session.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/SessionDetail"}
        "401": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /v1/sessions/{id}/next-question:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      operationId: getNextQuestion
      tags: [turns]
      summary: The agent's next question (side-effect free)
      description: "The question the served policy asks next, with its candidates and masked categories, or done; asking does not change the session."
      responses:
        "200":
          description: The pending question, or done.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/NextQuestion"}
        "401": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /v1/sessions/{id}/turns:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    post:
      operationId: postTurn
      tags: [turns]
      summary: Record the answer to the pending question
      description: >
        Idempotent by turn: the same turn, question, text, chooser and
        asked text again returns
        200 with the current state and header `Idempotent-Replay: true`;
        other content for a recorded turn, an out-of-order turn, or a
        question that is not the pending one is 409. A 2xx answer means the
        turn is on disk.
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/PostTurn"}
      responses:
        "200":
          description: Recorded; the new prediction and the next question.
          headers:
            Idempotent-Replay:
              description: >
                "true" when this request repeated a recorded turn: nothing
                was stored, the body is the current state.
              schema: {type: string, enum: ["true"]}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/TurnResult"}
        "400": {$ref: "#/components/responses/Problem"}
        "401": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
        "413": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /v1/sessions/{id}/prediction:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    get:
      operationId: getPrediction
      tags: [turns]
      summary: The running prediction
      description: "P(MCI), the label and the stop rule's advice after the answered turns."
      responses:
        "200":
          description: The prediction after the answered turns.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Prediction"}
        "401": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /v1/sessions/{id}/end:
    parameters:
      - {name: id, in: path, required: true, schema: {type: string}}
    post:
      operationId: endSession
      tags: [sessions]
      summary: Close the session and store its episode
      description: "Ends the session (the optional reason is stored) and stores its episode; a second end is 409 session-ended."
      requestBody:
        required: false
        content:
          application/json:
            schema:
              type: object
              additionalProperties: false
              properties:
                reason: {type: string, minLength: 1, maxLength: 200, description: characters (code points)}
      responses:
        "200":
          description: Ended.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/SessionEnded"}
        "400": {$ref: "#/components/responses/Problem"}
        "401": {$ref: "#/components/responses/Problem"}
        "404": {$ref: "#/components/responses/Problem"}
        "409": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
  /v1/participant-deletions:
    post:
      operationId: deleteParticipant
      tags: [administration]
      summary: Delete every session of a participant
      description: "Deletes every session whose participant_ref is the one given, with its turns and episode, from the store and from the running server, in one transaction, and records it in the audit log (the session ids and counts, never the reference or any answer). Admin tokens only (403 otherwise). A reference with no sessions deletes nothing and answers 200 with zero counts."
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              additionalProperties: false
              required: [participant_ref]
              properties:
                participant_ref: {type: string, minLength: 1, maxLength: 200, description: characters (code points)}
      responses:
        "200":
          description: Deleted.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/ParticipantDeleted"}
        "400": {$ref: "#/components/responses/Problem"}
        "401": {$ref: "#/components/responses/Problem"}
        "403": {$ref: "#/components/responses/Problem"}
        "429": {$ref: "#/components/responses/Problem"}
        "503": {$ref: "#/components/responses/Problem"}
        "415": {$ref: "#/components/responses/Problem"}
        "405": {$ref: "#/components/responses/MethodNotAllowed"}
components:
  securitySchemes:
    bearer: {type: http, scheme: bearer}
  responses:
    Problem:
      description: An error (RFC 9457).
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    MethodNotAllowed:
      description: The path does not take this method (RFC 9457 problem).
      headers:
        Allow:
          description: The methods the path takes, e.g. "GET, HEAD, POST".
          schema: {type: string}
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
  schemas:
    BundleManifest:
      description: manifest.json of the loaded bundle (the schema is schema/bundle-manifest.schema.json).
      $ref: "bundle-manifest.schema.json"
    Problem:
      type: object
      required: [type, title, status, detail]
      additionalProperties: false
      properties:
        type:
          description: >
            "about:blank" when the status code says all there is; otherwise
            one of the URIs below, which tell apart cases that share a status
            code (a client should branch on `type`, never on `detail`).
            401 https://screener.invalid/problems/token-missing: no
            `Authorization: Bearer` header.
            401 https://screener.invalid/problems/token-invalid: the token is
            unknown, revoked or expired.
            409 https://screener.invalid/problems/turn-conflict: this turn
            number is already recorded with other content (a retry must send
            the same question_id and response_text).
            409 https://screener.invalid/problems/turn-out-of-order: the turn
            is not the next one (stored turns + 1; the detail names it).
            409 https://screener.invalid/problems/turn-already-stored: the
            store already holds this turn although this server had not seen
            it (another writer); fetch the session and continue from there.
            409 https://screener.invalid/problems/not-pending-question:
            question_id is not the question the session is waiting for (and
            chosen_by is not clinician).
            409 https://screener.invalid/problems/question-not-askable: a
            clinician's question the session cannot ask now (already asked,
            its category masked, goodbye, or before the greeting).
            409 https://screener.invalid/problems/session-ended: the session
            has ended (a turn or a second end).
            409 https://screener.invalid/problems/screening-finished: the
            screening has asked its last question; end the session.
            409 https://screener.invalid/problems/session-stale: the stored
            turns do not replay through the loaded bundle (it was created with
            another); the session stays readable but takes no turns.
            415 https://screener.invalid/problems/unsupported-media-type: a
            request body sent with another Content-Type than application/json.
          anyOf:
            - {const: "about:blank"}
            - enum:
                - https://screener.invalid/problems/token-missing
                - https://screener.invalid/problems/token-invalid
                - https://screener.invalid/problems/turn-conflict
                - https://screener.invalid/problems/turn-out-of-order
                - https://screener.invalid/problems/turn-already-stored
                - https://screener.invalid/problems/not-pending-question
                - https://screener.invalid/problems/question-not-askable
                - https://screener.invalid/problems/session-ended
                - https://screener.invalid/problems/screening-finished
                - https://screener.invalid/problems/session-stale
                - https://screener.invalid/problems/unsupported-media-type
        title: {type: string}
        status: {type: integer, minimum: 400, maximum: 599}
        detail: {type: string}
    Health:
      type: object
      required: [status]
      additionalProperties: false
      properties:
        status: {const: ok}
    Ready:
      type: object
      required: [status, bundle_id]
      additionalProperties: false
      properties:
        status: {const: ready}
        bundle_id: {type: string}
    Question:
      type: object
      required: [id, text, category]
      additionalProperties: false
      properties:
        id: {type: string}
        text: {type: string}
        category: {type: string}
    CreateSession:
      type: object
      required: [participant_ref]
      additionalProperties: false
      properties:
        participant_ref: {type: string, minLength: 1, maxLength: 200, description: "characters (code points); also at most 800 bytes"}
        mode: {enum: [live, simulated], description: "live when absent"}
        simulator: {type: string, description: a participant id of the bundle (simulated mode only)}
        max_turns: {type: integer, minimum: 1, maximum: 35, description: "questions after the greeting; 35 when absent"}
    PostTurn:
      type: object
      required: [turn, question_id]
      additionalProperties: false
      properties:
        turn: {type: integer, minimum: 1, description: 1-based index of the turn being answered (1 is the greeting)}
        question_id: {type: string, description: "the pending question (chosen_by agent), or any catalogue question the session may ask now (chosen_by clinician)"}
        response_text: {type: string, maxLength: 16384, description: "required (non-empty) in live mode; ignored in simulated mode. maxLength counts characters (code points); the body limit (--body-limit, 64 KiB by default) bounds the bytes"}
        chosen_by:
          enum: [agent, clinician]
          description: >
            Who chose the question (agent when absent): the served policy's suggestion (agent) or
            the clinician (another catalogue question: not asked yet, its
            category not masked, not goodbye, not before the greeting). The
            agent continues from the state after this answer.
        question_text:
          type: string
          minLength: 1
          maxLength: 1000
          description: the question as actually asked, when the clinician reworded it or filled a slot (stored with the turn; omit when the catalogue text was asked)
    Candidate:
      type: object
      required: [id, value]
      additionalProperties: false
      properties:
        id: {type: string}
        value: {type: number, description: "the served policy's value for this question (its kind: NextQuestion.value_kind)"}
    NextQuestion:
      type: object
      required: [done]
      additionalProperties: false
      properties:
        done: {type: boolean}
        turn: {type: integer, minimum: 1}
        question: {$ref: "#/components/schemas/Question"}
        policy: {type: string, enum: [dqn, greedy, ranked], description: the bundle's served question policy}
        value_kind: {type: string, enum: [q_value, expected_information], description: "what candidates' values are: the agent's Q-value (expected return in log-score units) or the expected information of the answer (nats)"}
        candidates:
          type: array
          maxItems: 3
          items: {$ref: "#/components/schemas/Candidate"}
        masked_categories:
          type: array
          items: {type: string}
    Prediction:
      type: object
      description: >-
        P(MCI) is the bundle's calibrated answer model over every answer so far
        (greeting included); early_stop is the bundle's stop rule (manifest
        stop_rule: at least min_answers answers and max(P(MCI), P(NL)) >= confidence).
      required: [turns, answers, label, p_mci, p_nl, tau, confident_streak, early_stop, p_mci_low, p_mci_high, outlook_answers]
      additionalProperties: false
      properties:
        turns: {type: integer, minimum: 0, description: answered turns}
        answers: {type: integer, minimum: 0, description: answers the prediction rests on (greeting included)}
        label: {enum: [MCI, NL, null]}
        p_mci: {type: [number, "null"], minimum: 0, maximum: 1}
        p_nl: {type: [number, "null"], minimum: 0, maximum: 1}
        tau: {type: integer, minimum: 0, description: the agent environment's count of confident turns (part of its state)}
        confident_streak: {type: integer, minimum: 0, description: "consecutive latest turns with max(P(MCI), P(NL)) >= the stop rule's confidence (informational)"}
        early_stop: {type: boolean, description: the bundle's stop rule advises stopping now}
        p_mci_low: {type: [number, "null"], minimum: 0, maximum: 1, description: "the outlook's lower end: after the outlook_answers questions left in the budget, P(MCI) is at least this with 90% probability under the bundle's answer model (null with p_mci; p_mci when none is left)"}
        p_mci_high: {type: [number, "null"], minimum: 0, maximum: 1, description: "the outlook's upper end: at most this with 90% probability, so the range holds 80%"}
        outlook_answers: {type: integer, minimum: 0, description: "the questions left in the budget (capped at those still askable) that the outlook looks ahead"}
    SessionSummary:
      type: object
      required: [session_id, participant_ref, mode, max_turns, status, bundle_id, created_ms, turns]
      properties:
        session_id: {type: string}
        participant_ref: {type: string}
        mode: {enum: [live, simulated]}
        simulator: {type: string}
        max_turns: {type: integer}
        status: {enum: [open, ended]}
        bundle_id: {type: string}
        created_ms: {type: integer}
        turns: {type: integer}
    SessionCreated:
      allOf:
        - {$ref: "#/components/schemas/SessionSummary"}
        - type: object
          required: [next_question]
          properties:
            next_question: {$ref: "#/components/schemas/NextQuestion"}
    ParticipantDeleted:
      type: object
      required: [deleted]
      additionalProperties: false
      properties:
        deleted:
          type: object
          required: [sessions, turns, episodes]
          additionalProperties: false
          properties:
            sessions: {type: integer, minimum: 0}
            turns: {type: integer, minimum: 0}
            episodes: {type: integer, minimum: 0}
    SessionEnded:
      allOf:
        - {$ref: "#/components/schemas/SessionSummary"}
        - type: object
          properties:
            prediction: {$ref: "#/components/schemas/Prediction"}
    SessionDetail:
      allOf:
        - {$ref: "#/components/schemas/SessionSummary"}
        - type: object
          required: [transcript]
          properties:
            transcript:
              type: array
              items:
                type: object
                required: [turn, question_id, question_text, response_text, p_mci, tau, chosen_by]
                additionalProperties: false
                properties:
                  turn: {type: integer}
                  question_id: {type: string}
                  question_text: {type: string, description: the text asked (the catalogue's unless reworded)}
                  response_text: {type: string}
                  p_mci: {type: number}
                  tau: {type: integer}
                  chosen_by: {enum: [agent, clinician], description: who chose the question}
            prediction: {$ref: "#/components/schemas/Prediction"}
            next_question: {$ref: "#/components/schemas/NextQuestion"}
            stale: {type: string, description: why the session refuses new turns after a restart with another bundle}
    TurnResult:
      type: object
      required: [turn, prediction, next_question]
      additionalProperties: false
      properties:
        turn: {type: integer}
        prediction: {$ref: "#/components/schemas/Prediction"}
        next_question: {$ref: "#/components/schemas/NextQuestion"}
    SessionList:
      type: object
      required: [sessions, next]
      additionalProperties: false
      properties:
        sessions:
          type: array
          items:
            type: object
            required: [session_id, participant_ref, mode, status, max_turns, bundle_id, created_ms]
            additionalProperties: false
            properties:
              session_id: {type: string}
              participant_ref: {type: string}
              mode: {enum: [live, simulated]}
              status: {enum: [open, ended]}
              max_turns: {type: integer}
              bundle_id: {type: string}
              created_ms: {type: integer}
        next: {type: [string, "null"]}
