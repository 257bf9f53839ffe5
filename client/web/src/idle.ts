// Automatic sign-out on a shared clinic computer: after `minutes` without a
// key press, click or touch, `onIdle` runs once (the page forgets the token;
// drafts stay, drafts.ts). The clock is injectable for the unit tests.

export interface Clock {
  now(): number;
  every(ms: number, f: () => void): () => void; // returns a cancel function
}

export const realClock: Clock = {
  now: () => Date.now(),
  every: (ms, f) => {
    const id = setInterval(f, ms);
    return () => clearInterval(id);
  },
};

export class IdleTimer {
  private last: number;
  private cancel: (() => void) | null = null;

  constructor(
    private readonly minutes: number,
    private readonly onIdle: () => void,
    private readonly clock: Clock = realClock,
  ) {
    this.last = clock.now();
  }

  start(): void {
    this.stop();
    this.last = this.clock.now();
    this.cancel = this.clock.every(1000, () => this.check());
  }
  stop(): void {
    this.cancel?.();
    this.cancel = null;
  }
  touch(): void {
    this.last = this.clock.now();
  }
  check(): void {
    if (this.cancel !== null && this.clock.now() - this.last >= this.minutes * 60_000) {
      this.stop();
      this.onIdle();
    }
  }
}
