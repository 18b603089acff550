//! The allocator counts what it is asked for, and nothing when nothing is allocated.

#[global_allocator]
static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;

#[test]
fn allocations_and_growth_are_counted() {
    let before = counting_alloc::allocations();
    let mut v: Vec<u64> = Vec::with_capacity(4);
    v.extend([1, 2, 3, 4]);
    assert_eq!(counting_alloc::allocations() - before, 1);
    v.push(5);
    assert_eq!(
        counting_alloc::allocations() - before,
        2,
        "the growth is a reallocation"
    );
    let quiet = counting_alloc::allocations();
    let sum: u64 = v.iter().sum();
    v.clear();
    v.extend([sum; 3]);
    assert_eq!(counting_alloc::allocations(), quiet);
}
