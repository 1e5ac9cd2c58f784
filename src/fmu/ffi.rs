//! C-boundary helpers of the FMI faces: slices from C arrays (NULL checked) and the text of a
//! caught panic.

/// A slice from a C array; `None` when `n > 0` and the pointer is NULL.
///
/// # Safety
/// A non-NULL `p` must point to `n` valid values for the returned lifetime.
pub unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(p, n))
    }
}

/// A mutable slice from a C array; `None` when `n > 0` and the pointer is NULL.
///
/// # Safety
/// A non-NULL `p` must point to `n` valid, unaliased values for the returned lifetime.
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(p, n))
    }
}

/// The message of a caught panic.
pub fn panic_text(p: &(dyn std::any::Any + Send)) -> &str {
    if let Some(s) = p.downcast_ref::<&str>() {
        s
    } else if let Some(s) = p.downcast_ref::<String>() {
        s
    } else {
        "unknown panic"
    }
}
