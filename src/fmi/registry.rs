//! The registry of live instances: what an `fmi2Component` handle names, checked without ever
//! reading memory behind a caller's pointer.
//!
//! A handle is an opaque token, not an address: `generation << 24 | slot index`. The slot holds
//! the instance and its type, and one atomic word: the token of the live occupant (0 when empty)
//! with a busy bit, so that checking a handle and taking its instance for a call is one
//! compare-exchange, and so
//! - a stale handle (its instance freed, the slot perhaps reused) carries an older generation and
//!   is refused, however many instances came since;
//! - a handle of another FMU library loaded in the same process (even one with the same GUID)
//!   is refused, because each library's generations start at its own random 39-bit base and its
//!   instances have another type (the probability that a foreign token matches a live one is
//!   below 2⁻³⁹ per call);
//! - a call on an instance that is already inside a call, from another thread or re-entered from
//!   the host's logger callback, finds the busy bit set and is refused ([`Refusal::Busy`])
//!   instead of racing; the thread inside the logger callback is noted only while the callback
//!   runs ([`CallingBack`]), the one way a call can come back on the same thread, so that the
//!   per-call path reads no thread id;
//! - fmi2FreeInstance on a busy instance is deferred: the call in progress frees it when it
//!   returns, so the memory it is using stays valid and no instance is freed twice.
//!
//! Lookups take no lock but the instance's busy bit. The slots are one static array (zero-initialized,
//! so only the pages of slots in use are ever touched) and the free list is threaded through
//! them: the registry allocates nothing itself, so a host that unloads the library leaks nothing
//! of ours. At most [`CAPACITY`] instances live at once; one more is refused by name.
//!
//! Its `unsafe` is that word's lock (the occupant in an `UnsafeCell`: std's `Mutex` would cost
//! each call a second atomic and poison bookkeeping it never needs, a panic being always caught
//! inside the call) and the downcast after the inline type test.

use std::any::{Any, TypeId};
use std::cell::{Cell, UnsafeCell};
use std::sync::atomic::{fence, AtomicU32, AtomicU64, Ordering};
use std::sync::Mutex;

use super::logging::Logger;

const INDEX_BITS: u32 = 24;
const INDEX_MASK: u64 = (1 << INDEX_BITS) - 1;
/// Generations use bits 24..63, so a token is never negative as a signed 64-bit value.
const GENERATION_MASK: u64 = (1 << 39) - 1;
/// The top bit of a slot's `state`: a call holds the occupant. No token has it.
const BUSY: u64 = 1 << 63;
/// Live instances at once per library.
pub const CAPACITY: usize = 1 << 16;
// `slot_of` masks an index with `CAPACITY - 1`.
const _: () = assert!(CAPACITY.is_power_of_two() && CAPACITY <= 1 << INDEX_BITS);
/// Free-list links hold index + 1, so 0 is "none" and every slot starts as all zero bytes (the
/// array then lives in .bss, not as 8 MiB of initialized data in the binary).
const NO_SLOT: u32 = 0;

/// What a slot holds while an instance lives in it: the type-erased instance, with its type's
/// id read once at insert, so that the per-call type test is a compare, not a call through the
/// `Any` vtable.
struct Occupant {
    type_id: TypeId,
    instance: Box<dyn Any + Send>,
}

impl Occupant {
    fn new<T: Any + Send>(instance: T) -> Self {
        Occupant {
            type_id: TypeId::of::<T>(),
            instance: Box::new(instance),
        }
    }

    /// The instance, if it is a `T`.
    #[inline(always)]
    fn get_mut<T: Any>(&mut self) -> Option<&mut T> {
        if self.type_id != TypeId::of::<T>() {
            return None;
        }
        let instance: *mut (dyn Any + Send) = &mut *self.instance;
        // SAFETY: `type_id` is the id of the type boxed in `instance` (both set together, by
        // `Occupant::new` only, and never changed), so the box holds a `T`; the cast drops the
        // vtable and keeps the data pointer, as `downcast_mut` does after its own (vtable) test.
        Some(unsafe { &mut *instance.cast::<T>() })
    }
}

struct Slot {
    /// The live occupant's token (0 when empty), with [`BUSY`] while a [`Held`] has it.
    state: AtomicU64,
    /// Reached only through a [`Held`], or by `insert` while the slot is empty.
    occupant: UnsafeCell<Option<Occupant>>,
    /// The token whose free was requested while its instance was busy.
    free_requested: AtomicU64,
    /// The thread inside the occupant's logger callback ([`CallingBack`]), for the refusal's
    /// message; 0 outside callbacks.
    owner: AtomicU64,
    /// How many occupants this slot has had (the generation is this library's base plus it).
    uses: AtomicU64,
    /// The next free slot + 1 while this one is free (guarded by the [`ALLOCATION`] mutex).
    next_free: AtomicU32,
    /// A copy of the occupant's logger, for refusals while the occupant is busy.
    reporter: Mutex<Option<(u64, Logger)>>,
}

// SAFETY: `occupant` is the one field that is not `Sync`. It is used by one thread at a time:
// by the one `Held` of the slot (made by the compare-exchange that sets `BUSY`, which fails while
// it is set, and which the `Held` clears when it drops), or by `insert` on a slot taken off the
// free list, whose `state` is 0 (no compare-exchange takes it: tokens are never 0) and whose last
// `Held` let go before the slot went on the list. Its contents are `Send`.
unsafe impl Sync for Slot {}

impl Slot {
    const fn new() -> Self {
        Slot {
            state: AtomicU64::new(0),
            occupant: UnsafeCell::new(None),
            free_requested: AtomicU64::new(0),
            owner: AtomicU64::new(0),
            uses: AtomicU64::new(0),
            next_free: AtomicU32::new(NO_SLOT),
            reporter: Mutex::new(None),
        }
    }

    /// Whether `token` is this slot's live occupant's (busy or not).
    fn holds(&self, token: u64) -> bool {
        token != 0 && self.state.load(Ordering::Acquire) & !BUSY == token
    }
}

/// The occupant of a slot, taken for one call: the slot's `state` is `token | BUSY` while this
/// lives. Acquire on taking, Release on letting go: each holder sees what the last one wrote.
struct Held {
    slot: &'static Slot,
    token: u64,
    /// What `state` becomes when this drops: the token, or 0 once the occupant is gone.
    release_to: u64,
}

impl Held {
    /// The occupant of `token`'s slot, or the slot's state that refused it.
    #[inline(always)]
    fn take(slot: &'static Slot, token: u64) -> Result<Held, u64> {
        // A non-positive token is 0 or has `BUSY` set: never a live one (see `GENERATION_MASK`).
        if (token as i64) <= 0 {
            return Err(0);
        }
        slot.state
            .compare_exchange(token, token | BUSY, Ordering::Acquire, Ordering::Relaxed)
            .map(|_| Held {
                slot,
                token,
                release_to: token,
            })
    }

    #[inline(always)]
    fn occupant(&mut self) -> &mut Option<Occupant> {
        // SAFETY: this `Held` is the slot's only one (see `Slot`'s `Sync`), so nothing else uses
        // the occupant while the borrow, bounded by `&mut self`, lasts.
        unsafe { &mut *self.slot.occupant.get() }
    }

    /// The occupant, removed: the slot is empty (state 0) when this drops.
    fn vacate(&mut self) -> Option<Occupant> {
        self.release_to = 0;
        self.occupant().take()
    }
}

impl Drop for Held {
    #[inline(always)]
    fn drop(&mut self) {
        self.slot.state.store(self.release_to, Ordering::Release);
    }
}

static SLOTS: [Slot; CAPACITY] = [const { Slot::new() }; CAPACITY];

/// Slots handed out so far, the head of the free list threaded through `Slot::next_free`, and
/// the number of live instances.
struct Allocation {
    next: usize,
    free_head: u32,
    live: usize,
}

static ALLOCATION: Mutex<Allocation> = Mutex::new(Allocation {
    next: 0,
    free_head: NO_SLOT,
    live: 0,
});

/// This library's random generation base (see the module docs).
fn generation_base() -> u64 {
    static BASE: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *BASE.get_or_init(|| unpredictable(&BASE as *const _ as usize) & GENERATION_MASK)
}

/// A value that differs between loaded copies of this library and between processes: the
/// address of one of its statics (each mapping has its own), the process id and the clock, mixed
/// (splitmix64). Not std's RandomState: on Windows it imports bcryptprimitives.dll, which older
/// Windows and Wine lack, and an FMU's DLL must load wherever the FMU is used.
pub(crate) fn unpredictable(address: usize) -> u64 {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64);
    let mut z = (address as u64) ^ nanos.rotate_left(17) ^ u64::from(std::process::id()) << 40;
    for _ in 0..2 {
        z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
    }
    z
}

/// The slot `token` names. The index bits above [`CAPACITY`] are masked off, not tested (no
/// bounds check per call): a live token has none set, so the token compare that follows every
/// lookup refuses a handle that has.
#[inline(always)]
fn slot_of(token: u64) -> &'static Slot {
    &SLOTS[token as usize & (CAPACITY - 1)]
}

/// An id per thread, for "in use by another thread" against "re-entered on this thread".
fn thread_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    thread_local!(static ID: Cell<u64> = const { Cell::new(0) });
    ID.with(|id| {
        if id.get() == 0 {
            id.set(NEXT.fetch_add(1, Ordering::Relaxed));
        }
        id.get()
    })
}

/// Why a handle was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// NULL, never handed out by this library, freed, or of another model.
    Unknown,
    /// Inside another call: from another thread, or (`same_thread`) re-entered from the
    /// instance's logger callback on the thread that is inside it.
    Busy { same_thread: bool },
}

impl Refusal {
    pub fn describe(self, function: &str) -> String {
        match self {
            Refusal::Unknown => format!(
                "{function}: the instance handle is not a live instance of this FMU (NULL, freed, or another FMU's); call refused"
            ),
            Refusal::Busy { same_thread: true } => format!(
                "{function}: the instance is busy in another call on this thread (re-entered from the logger callback); call refused"
            ),
            Refusal::Busy { same_thread: false } => {
                format!("{function}: the instance is in use by another thread; call refused")
            }
        }
    }
}

/// Registers a new instance with a copy of its logger (for [`report`]) and returns its handle
/// (never 0).
pub fn insert<T: Any + Send>(instance: T, reporter: Logger) -> Result<u64, String> {
    insert_with(|_| instance, reporter)
}

/// [`insert`] of the instance `make` builds for its handle (an instance whose logger must know
/// it: [`Logger::speaking_for`]).
pub fn insert_with<T: Any + Send>(
    make: impl FnOnce(u64) -> T,
    reporter: Logger,
) -> Result<u64, String> {
    let index = {
        let mut a = ALLOCATION.lock().unwrap_or_else(|e| e.into_inner());
        let i = if a.free_head != NO_SLOT {
            let i = a.free_head as usize - 1;
            a.free_head = SLOTS[i].next_free.load(Ordering::Relaxed);
            i
        } else if a.next < CAPACITY {
            a.next += 1;
            a.next - 1
        } else {
            return Err(format!(
                "{CAPACITY} instances of this FMU are alive already; free one first"
            ));
        };
        a.live += 1;
        i
    };
    let slot = &SLOTS[index];
    let base = generation_base();
    let mut generation = 0;
    while generation == 0 {
        generation = base.wrapping_add(slot.uses.fetch_add(1, Ordering::Relaxed)) & GENERATION_MASK;
    }
    let token = (generation << INDEX_BITS) | index as u64;
    let occupant = Some(Occupant::new(make(token)));
    // SAFETY: the slot came off the free list (or was never used): its state is 0, so no `Held`
    // of it exists or can be made until the store below, and the last one let go before the
    // slot went on the list (see `Slot`'s `Sync`); the allocation mutex orders that before this.
    unsafe { *slot.occupant.get() = occupant };
    *slot.reporter.lock().unwrap_or_else(|e| e.into_inner()) = Some((token, reporter));
    slot.state.store(token, Ordering::Release);
    Ok(token)
}

/// A live, idle instance of type `T` taken for one call: the only way to reach an instance.
/// Its fields drop in declaration order: the busy bit cleared, then a free requested during the
/// call carried out.
pub struct Access<T> {
    held: Held,
    _free: FreeIfRequested,
    _type: std::marker::PhantomData<T>,
}

impl<T: Any + Send> Access<T> {
    pub fn get(&mut self) -> &mut T {
        self.held
            .occupant()
            .as_mut()
            .and_then(|o| o.get_mut::<T>())
            .expect("an Access is created only for a present occupant of its type")
    }
}

/// Takes the instance behind `token` for one call, or says why not.
pub fn access<T: Any + Send>(token: u64) -> Result<Access<T>, Refusal> {
    let slot = slot_of(token);
    let held = Held::take(slot, token).map_err(|now| refusal(slot, token, now))?;
    let mut access = Access {
        held,
        _free: FreeIfRequested { slot, token },
        _type: std::marker::PhantomData,
    };
    // Another model's: refused, `access`'s drop doing a free requested meanwhile.
    match access.held.occupant() {
        Some(o) if o.type_id == TypeId::of::<T>() => Ok(access),
        _ => Err(Refusal::Unknown),
    }
}

/// Runs `f` on the instance behind `token`, taken for the call (as [`access`] takes it), or
/// `refused` (with the instance not held) with why not. The per-call path of the ABI: inlined,
/// the type tested once (against the id stored at insert), and the release done by `Access`'s
/// two guards as locals, in its order: the busy bit cleared, then a requested free done.
#[inline]
pub fn with<T: Any + Send, R>(
    token: u64,
    f: impl FnOnce(&mut T) -> R,
    refused: impl FnOnce(Refusal) -> R,
) -> R {
    let slot = slot_of(token);
    // Locals drop in reverse order of declaration: `held`, then `_free`.
    let _free: FreeIfRequested;
    let mut held = match Held::take(slot, token) {
        Ok(held) => held,
        Err(now) => return refused(refusal(slot, token, now)),
    };
    _free = FreeIfRequested { slot, token };
    let Some(instance) = held.occupant().as_mut().and_then(|o| o.get_mut::<T>()) else {
        drop(held);
        return refused(Refusal::Unknown);
    };
    f(instance)
}

/// While alive: this thread is inside the logger callback of the instance behind a token (set
/// by the instance's [`Logger`] around the host's callback), so a call the callback makes on that
/// instance is refused as re-entered rather than as another thread's. Nested callbacks restore
/// the outer one's mark.
pub struct CallingBack {
    slot: Option<&'static Slot>,
    outer: u64,
}

impl CallingBack {
    /// Marks `token`'s slot (0, or a token no longer live: nothing is marked).
    pub fn enter(token: u64) -> CallingBack {
        let slot = Some(slot_of(token)).filter(|s| s.holds(token));
        let outer = slot.map_or(0, |s| s.owner.swap(thread_id(), Ordering::Relaxed));
        CallingBack { slot, outer }
    }
}

impl Drop for CallingBack {
    fn drop(&mut self) {
        if let Some(s) = self.slot {
            s.owner.store(self.outer, Ordering::Relaxed);
        }
    }
}

/// After the busy bit is cleared: the free requested during the call, carried out.
struct FreeIfRequested {
    slot: &'static Slot,
    token: u64,
}

impl Drop for FreeIfRequested {
    #[inline]
    fn drop(&mut self) {
        // The fence pairs with the one in `free`: either this load sees the request, or `free`'s
        // second try sees the busy bit cleared (a store-buffering pattern, which only SeqCst
        // fences rule out).
        fence(Ordering::SeqCst);
        if self.slot.free_requested.load(Ordering::Relaxed) == self.token {
            remove_if_idle(self.slot, self.token);
        }
    }
}

/// Why `token` was not taken, the slot's state being `now`: busy (by this thread from inside the
/// instance's logger callback, re-entered, or another), or not a live token.
#[cold]
#[inline(never)]
fn refusal(slot: &Slot, token: u64, now: u64) -> Refusal {
    if !busy_with(token, now) {
        return Refusal::Unknown;
    }
    let same_thread = slot.owner.load(Ordering::Relaxed) == thread_id();
    Refusal::Busy { same_thread }
}

/// Whether a slot whose state is `now` holds `token`'s live occupant inside a call.
fn busy_with(token: u64, now: u64) -> bool {
    token != 0 && now == token | BUSY
}

/// What [`free`] did.
#[derive(Debug, PartialEq, Eq)]
pub enum Freed<T> {
    /// The instance, now unregistered; the caller drops it.
    Now(Box<T>),
    /// The instance is busy: the call in progress frees it when it returns.
    Deferred,
}

/// Unregisters the instance behind `token` (of type `T`), or defers that while it is busy.
pub fn free<T: Any + Send>(token: u64) -> Result<Freed<T>, Refusal> {
    let slot = slot_of(token);
    match Held::take(slot, token) {
        Ok(held) => return take_occupant(held),
        Err(now) if !busy_with(token, now) => return Err(Refusal::Unknown),
        Err(_) => {}
    }
    slot.free_requested.store(token, Ordering::Relaxed);
    fence(Ordering::SeqCst);
    // The call may have ended between the failed try and the request: then nobody else will
    // see the request, so try once more. If that fails, the call is still on, or has ended and
    // carried the request out.
    match Held::take(slot, token) {
        Ok(held) => take_occupant(held),
        Err(_) => Ok(Freed::Deferred),
    }
}

fn take_occupant<T: Any + Send>(mut held: Held) -> Result<Freed<T>, Refusal> {
    match held.occupant() {
        Some(o) if o.type_id == TypeId::of::<T>() => {}
        // Another model's: refused, and a free requested meanwhile done (as after a call).
        _ => {
            let (slot, token) = (held.slot, held.token);
            drop(held);
            drop(FreeIfRequested { slot, token });
            return Err(Refusal::Unknown);
        }
    }
    let occupant = held.vacate().ok_or(Refusal::Unknown)?;
    let (slot, token) = (held.slot, held.token);
    drop(held);
    release_slot(slot, token);
    occupant
        .instance
        .downcast::<T>()
        .map(Freed::Now)
        .map_err(|_| Refusal::Unknown)
}

/// The deferred free, by the call that held the instance: type-erased, it just drops it.
#[cold]
#[inline(never)]
fn remove_if_idle(slot: &'static Slot, token: u64) {
    let Ok(mut held) = Held::take(slot, token) else {
        return; // another call got in first (its own exit will see the request), or it is gone
    };
    let occupant = held.vacate();
    drop(held);
    release_slot(slot, token);
    drop(occupant);
}

/// After the occupant left (state 0): the reporter and the request cleared, the slot listed free.
fn release_slot(slot: &'static Slot, token: u64) {
    *slot.reporter.lock().unwrap_or_else(|e| e.into_inner()) = None;
    let _ = slot
        .free_requested
        .compare_exchange(token, 0, Ordering::AcqRel, Ordering::Relaxed);
    let index = (token & INDEX_MASK) as usize;
    let mut a = ALLOCATION.lock().unwrap_or_else(|e| e.into_inner());
    slot.next_free.store(a.free_head, Ordering::Relaxed);
    a.free_head = index as u32 + 1;
    a.live -= 1;
}

/// Tells the host of the live instance behind `token` something while the instance itself may
/// be busy: through the copy of its logger (cloned out first, so a logger that calls back into
/// the FMU finds no lock of ours held). Unknown tokens have no host to tell.
pub fn report(token: u64, say: impl FnOnce(&Logger)) {
    let slot = slot_of(token);
    let logger = match &*slot.reporter.lock().unwrap_or_else(|e| e.into_inner()) {
        Some((t, log)) if *t == token => log.clone(),
        _ => return,
    };
    say(&logger);
}

/// Number of live instances (tests and diagnostics).
pub fn live() -> usize {
    ALLOCATION.lock().unwrap_or_else(|e| e.into_inner()).live
}
