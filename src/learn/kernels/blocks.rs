//! How a kernel walks a column: in groups of blocks small enough that
//! their values stay in registers, one monomorphised body per group size.

/// Runs `$block::<M, G..>(b0, args..)` over the blocks `0..blocks` of a
/// column, at most `$max` (1 to 3) blocks at a time.
macro_rules! by_blocks_of {
    ($max:literal, $blocks:expr, $block:ident[$($g:ty),*]($($arg:expr),* $(,)?)) => {{
        let blocks: usize = $blocks;
        let mut b = 0;
        while blocks - b > $max {
            $block::<$max, $($g),*>(b, $($arg),*);
            b += $max;
        }
        match blocks - b {
            0 => {}
            1 => $block::<1, $($g),*>(b, $($arg),*),
            2 if $max >= 2 => $block::<2, $($g),*>(b, $($arg),*),
            _ => $block::<$max, $($g),*>(b, $($arg),*),
        }
    }};
}

/// Runs `$block::<M>(b0, args..)` over the blocks `0..blocks` of a column,
/// at most 6 blocks (24 rows) at a time, whose values stay in registers.
macro_rules! by_blocks {
    ($blocks:expr, $block:ident($($arg:expr),* $(,)?)) => {{
        let blocks: usize = $blocks;
        let mut b = 0;
        while blocks - b > 6 {
            $block::<6>(b, $($arg),*);
            b += 6;
        }
        match blocks - b {
            0 => {}
            1 => $block::<1>(b, $($arg),*),
            2 => $block::<2>(b, $($arg),*),
            3 => $block::<3>(b, $($arg),*),
            4 => $block::<4>(b, $($arg),*),
            5 => $block::<5>(b, $($arg),*),
            _ => $block::<6>(b, $($arg),*),
        }
    }};
}
