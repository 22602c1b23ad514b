/* CAN controller driver (docs/vp-can.md): 3 transmit mailboxes, a 16-deep receive FIFO with frame-end timestamps,
 * 4 acceptance filters and one interrupt (VIC source IRQ_CAN0). The driver only touches registers; interrupt
 * handlers are the firmware's (vic_attach(IRQ_CAN0, …, handler) and can_enable_irq()). */
#ifndef BSP_CAN_H
#define BSP_CAN_H

#include <stdint.h>

/* One classic CAN frame. */
struct can_msg {
    uint32_t id;      /* 11-bit (standard) or 29-bit (extended) identifier */
    uint8_t extended; /* 1: 29-bit identifier */
    uint8_t remote;   /* 1: remote frame (no data) */
    uint8_t dlc;      /* 0..8 */
    uint8_t data[8];
    uint64_t time_ns; /* received frames: the end of the frame on the bus */
};

/* Resets the controller's interrupt state, disables every filter and enables the controller (loopback: own frames
 * are received too). Returns 0, or -1 if there is no CAN controller (ID register mismatch). */
int can_init(int loopback);
/* Queues `msg` on a free mailbox; returns the mailbox (0..2), or -1 if all three are busy. Among pending
 * mailboxes the bus sends the lowest identifier first. */
int can_send(const struct can_msg* msg);
/* Withdraws mailbox `mb`'s request if it has not started on the bus. */
void can_abort(unsigned mb);
/* Status bits of mailbox `mb` (CAN_MB_PENDING / DONE / ABORTED / ERROR). */
uint32_t can_mailbox_status(unsigned mb);
/* Takes the oldest received frame into `msg`; returns 1, or 0 if the receive FIFO is empty. */
int can_receive(struct can_msg* msg);
/* Frames waiting in the receive FIFO. */
unsigned can_rx_level(void);
/* Acceptance filter `n` (0..3): accepts frames whose identifier matches `id` in the bits of `mask` (standard or
 * extended as `extended`; the IDE bit is always compared). With no filter enabled every frame is accepted. */
void can_set_filter(unsigned n, uint32_t id, uint32_t mask, int extended);
void can_disable_filter(unsigned n);
/* Enables the given interrupts (CAN_INT_TX_DONE(n), CAN_INT_RX_PENDING, CAN_INT_RX_OVERFLOW, CAN_INT_ERROR). */
void can_enable_irq(uint32_t bits);
/* Pending enabled interrupts (INT_MASKED). */
uint32_t can_irq_status(void);
/* Acknowledges TX_DONE / RX_OVERFLOW / ERROR bits (RX_PENDING clears by reading the FIFO empty). */
void can_clear_irq(uint32_t bits);
/* Frames transmitted, received, lost to a full FIFO. */
uint32_t can_tx_count(void);
uint32_t can_rx_count(void);
uint32_t can_rx_dropped(void);

#endif
